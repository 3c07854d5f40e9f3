//! The built-in sweeps, embedded in the binary (`sweep --preset NAME`).

/// `(name, TOML text)` of every built-in sweep.
pub const SWEEPS: &[(&str, &str)] = &[("fig7-robustness", include_str!("../../sweeps/fig7-robustness.toml"))];

/// The TOML text of built-in sweep `name`.
pub fn get(name: &str) -> Option<&'static str> {
    SWEEPS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names, for error messages.
pub fn names() -> String {
    SWEEPS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
