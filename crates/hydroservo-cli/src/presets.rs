//! The built-in scenarios, embedded in the binary. `show` prints them as
//! they are; `run --preset` accepts them unchanged.

/// `(name, TOML text)` of every preset, in the order `list` prints them.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "open-loop-sine",
        include_str!("../presets/open-loop-sine.toml"),
    ),
    ("linear-sim", include_str!("../presets/linear-sim.toml")),
];

/// The TOML text of preset `name`.
pub fn get(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names, for error messages.
pub fn names() -> String {
    PRESETS
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}
