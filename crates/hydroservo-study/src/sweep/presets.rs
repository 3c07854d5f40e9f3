//! The built-in sweeps, embedded in the binary (`sweep --preset NAME`),
//! and the one lookup `show` uses for scenarios and sweeps alike.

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

/// The TOML text `show NAME` prints: a built-in scenario, else a built-in
/// sweep. The error names both lists.
pub fn show(name: &str) -> Result<&'static str, crate::error::InputError> {
    crate::presets::get(name).or_else(|| get(name)).ok_or_else(|| {
        crate::error::InputError::Message(format!(
            "no preset named {name:?} (scenarios: {}; sweeps: {})",
            crate::presets::names(),
            names()
        ))
    })
}

#[cfg(test)]
mod tests {
    /// `show` finds scenarios and sweeps, and names both lists when it finds neither.
    #[test]
    fn show_finds_scenarios_and_sweeps() {
        assert!(super::show("fig7-aflsc-lab").unwrap().contains("[hss1.control]"));
        assert!(super::show("fig7-robustness").unwrap().contains("[sweep]"));
        let e = super::show("nope").unwrap_err().to_string();
        assert!(
            e.contains("no preset named \"nope\"")
                && e.contains("open-loop-sine")
                && e.contains("sweeps: fig7-robustness"),
            "{e}"
        );
    }
}
