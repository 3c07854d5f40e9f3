//! The built-in scenarios, embedded in the binary. `show` prints them as
//! they are; `run --preset` accepts them unchanged.

/// `(name, TOML text)` of every preset, in the order `list` prints them.
pub const PRESETS: &[(&str, &str)] = &[
    ("open-loop-sine", include_str!("../presets/open-loop-sine.toml")),
    ("fig2-flpc-sim", include_str!("../presets/fig2-flpc-sim.toml")),
    ("fig3-flsc-sim", include_str!("../presets/fig3-flsc-sim.toml")),
    ("fig4-flsc-lab", include_str!("../presets/fig4-flsc-lab.toml")),
    ("fig6-aflsc-sim", include_str!("../presets/fig6-aflsc-sim.toml")),
    ("fig7-aflsc-lab", include_str!("../presets/fig7-aflsc-lab.toml")),
    ("linear-sim", include_str!("../presets/linear-sim.toml")),
    ("fig7-aflsc-lab-kalman", include_str!("../presets/fig7-aflsc-lab-kalman.toml")),
    ("fig7-aflsc-lab-60s", include_str!("../presets/fig7-aflsc-lab-60s.toml")),
    ("single-rod-open-loop", include_str!("../presets/single-rod-open-loop.toml")),
    ("single-rod-flsc-sim", include_str!("../presets/single-rod-flsc-sim.toml")),
    ("single-rod-pid-step", include_str!("../presets/single-rod-pid-step.toml")),
    ("pump-servo-step", include_str!("../presets/pump-servo-step.toml")),
    ("pump-servo-flsc-lab", include_str!("../presets/pump-servo-flsc-lab.toml")),
    ("three-link-flsc-sim", include_str!("../presets/three-link-flsc-sim.toml")),
];

/// The TOML text of preset `name`.
pub fn get(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names, for error messages.
pub fn names() -> String {
    PRESETS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
