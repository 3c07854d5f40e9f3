//! Bad input: a clear message naming the key, the value and the allowed
//! range, exit code 2, and no output written. A run that diverges: exit 1.

mod common;
use common::*;

/// Runs `scenario` (TOML text) and returns (exit code, stderr); asserts that
/// no output directory content was written.
fn run_text(scenario: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scenario).unwrap();
    let out = dir.path().join("out");
    let o = hydroservo(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let written = out.exists() && std::fs::read_dir(&out).unwrap().next().is_some();
    let code = o.status.code().unwrap();
    if code != 0 {
        assert!(!written, "a failed run wrote outputs");
    }
    (code, stderr(&o))
}

fn assert_bad(scenario: &str, needles: &[&str]) {
    let (code, err) = run_text(scenario);
    assert_eq!(code, 2, "expected exit 2 for {scenario:?}, got {code}: {err}");
    for n in needles {
        assert!(err.contains(n), "message lacks {n:?}: {err}");
    }
}

#[test]
fn missing_and_unreadable_files() {
    let o = hydroservo(&["run", "/nonexistent/s.toml", "--out", "/tmp/never"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read scenario file /nonexistent/s.toml"), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    // A directory is not a readable scenario.
    let o = hydroservo(&["run", dir.path().to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read scenario file"), "{}", stderr(&o));
    let o = hydroservo(&["run", "--preset", "nope", "--out", "/tmp/never"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no preset named \"nope\"") && stderr(&o).contains("open-loop-sine"));
    let o = hydroservo(&["run", "--out", "/tmp/never"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn syntax_errors_and_unknown_keys_name_line_and_column() {
    assert_bad("duration = 4.0\nsample_rate = = 3\n", &["line 2", "column"]);
    assert_bad(
        "duration = 4.0\n[plant]\nkind = \"robot\"\nsuply_pressure_bar = 100\n",
        &["suply_pressure_bar", "line 4", "column 1", "supply_pressure_bar"],
    );
    assert_bad("[hss1.cylinder]\npiston_aera = 0.002\n", &["piston_aera", "line 2"]);
    // A key that exists, but not for this kind.
    assert_bad("[hss1.control]\nkind = \"linear\"\nlambda = 1e-8\n", &["hss1.control.lambda", "linear"]);
    assert_bad("[integrator]\nmethod = \"dopri5\"\nsubsteps = 3\n", &["integrator.substeps", "dopri5"]);
    assert_bad("[plant]\nkind = \"robot\"\nmass = 3.0\n", &["plant.mass", "robot"]);
    assert_bad("[plant]\nkind = \"truck\"\n", &["plant.kind", "\"truck\"", "\"robot\", \"actuator\""]);
}

#[test]
fn physically_impossible_values_name_key_value_and_range() {
    assert_bad("[hss1.cylinder]\npiston_area = -0.002\n", &["hss1.cylinder.piston_area = -0.002", "> 0"]);
    assert_bad("[hss2.cylinder]\npiston_area = 0.0\n", &["hss2.cylinder.piston_area = 0", "> 0"]);
    assert_bad("[hss1.cylinder]\ndead_volume_a = 0.0\n", &["hss1.cylinder.dead_volume_a = 0", "> 0"]);
    assert_bad("[hss1.cylinder]\nstroke = -0.1\n", &["hss1.cylinder.stroke = -0.1", "in [0.001, 100] m"]);
    assert_bad("[hss2.cylinder]\nbulk_modulus = 0.0\n", &["hss2.cylinder.bulk_modulus = 0", "> 0"]);
    assert_bad("[plant.arm]\nm1 = -15.0\n", &["plant.arm.m1 = -15", "in (0, 10000000] kg"]);
    assert_bad("[plant]\nkind = \"actuator\"\nmass = 0.0\n", &["plant.mass = 0", "in (0, 10000000] kg"]);
    assert_bad(
        "[plant]\nsupply_pressure_bar = 1.0\ntank_pressure_bar = 2.0\n",
        &["plant.supply_pressure_bar = 1", "> plant.tank_pressure_bar = 2 bar"],
    );
    assert_bad("[hss1]\ninitial_position = 0.3\n", &["hss1.initial_position = 0.3", "[0, 0.25]"]);
    assert_bad("[hss2]\ninitial_position = -0.01\n", &["hss2.initial_position = -0.01", "[0, 0.12]"]);
    assert_bad("[hss1.mount]\nl_min = 0.5\n", &["hss1.mount.l_min", "0.5", "pin distance"]);
    assert_bad("[hss2.mount]\na = 0.01\nb = 0.01\n", &["hss2.mount.l_min", "pin distance"]);
    assert_bad("sample_rate = 0.0\n", &["sample_rate = 0", "> 0"]);
    assert_bad("sample_rate = -5.0\n", &["sample_rate = -5", "> 0"]);
    assert_bad("[integrator]\nsubsteps = 0\n", &["integrator.substeps = 0", "[1, 100000]"]);
    assert_bad("[integrator]\nsubsteps = -3\n", &["integrator.substeps = -3"]);
    assert_bad("duration = 0.0\n", &["duration = 0", "> 0"]);
    assert_bad("duration = -1.0\n", &["duration = -1", "> 0"]);
    assert_bad("[integrator]\nmethod = \"dopri5\"\nrtol = 0.0\n", &["integrator.rtol = 0"]);
    assert_bad("[hss1.reference]\namplitude = 0.2\n", &["hss1.reference.amplitude = 0.2", "stroke"]);
    assert_bad("[hss1.control]\nkind = \"linear\"\ngain_margin = 0.5\n", &["hss1.control.gain_margin = 0.5", "> 1"]);
    // A load the supply cannot hold.
    assert_bad("[plant.arm]\npayload = 5000.0\n", &["static load", "the supply can hold"]);
}

#[test]
fn out_that_is_a_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    let o = hydroservo(&["run", "--preset", "open-loop-sine", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("exists and is not a directory"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn a_diverging_run_exits_1_naming_time_and_variable() {
    // An end stop of 1e15 N/m rings at 1.2e6 rad/s, far beyond RK4's reach
    // at h = 0.1 ms: the run blows up when the piston hits it at 0.3 s. (A
    // step too long for the hydraulic mode itself is refused up front.)
    let (code, err) = run_text(
        "duration = 5.0\n[plant]\nkind = \"actuator\"\n[hss1.cylinder]\nend_stop_stiffness = 1e15\n\
         [hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"step\"\nfinal = 1.0\n",
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("non-finite at t = "), "{err}");
    assert!(["[m]", "[Pa]", "[rad/s]"].iter().any(|unit| err.contains(unit)), "names the variable: {err}");
    // The same step on the step the mode needs is refused before running.
    let (code, err) = run_text("duration = 2.0\nsample_rate = 10.0\n[integrator]\nsubsteps = 1\n");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("integrator.substeps = 1: must be at least 8 for hss1's fastest mode"), "{err}");
    // Heun, SSPRK3 and AB3 are held to each mode's own growth per step:
    // the lightly damped 198 rad/s mode of hss1 needs 51, 13 and 31
    // substeps, hss2's 240 rad/s one 62, 15 and 37 (AB3's region reaches
    // about 0.72 up the imaginary axis: 0.1 s / 37 x 1.1 x 240 rad/s =
    // 0.71), and the numbers named are the first the check accepts. (The
    // check sees the modes at the valve's null; one the open valve adds
    // can still diverge, and is then named with its time.)
    for (method, hss1, hss2) in [("heun", 51, 62), ("ssprk3", 13, 15), ("ab3", 31, 37)] {
        let text = |n: usize| {
            format!("duration = 0.2\nsample_rate = 10.0\n[integrator]\nmethod = \"{method}\"\nsubsteps = {n}\n")
        };
        let (code, err) = run_text(&text(1));
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(&format!("integrator.substeps = 1: must be at least {hss1} for hss1")), "{err}");
        assert!(err.contains(&format!("{method} needs |R(1.1 lambda h)|")), "{err}");
        assert!(err.contains("<= 1 on every mode"), "{err}");
        let (_, err) = run_text(&text(hss1));
        assert!(err.contains(&format!("must be at least {hss2} for hss2")), "{err}");
        let (_, err) = run_text(&text(hss2 - 1));
        assert!(err.contains(&format!("must be at least {hss2} for hss2")), "{err}");
        let (_, err) = run_text(&text(hss2));
        assert!(!err.contains("integrator.substeps"), "{method} with {hss2} substeps: {err}");
    }
}

#[test]
fn a_duration_between_two_samples_is_refused_with_the_nearest_ones() {
    let (code, err) = run_text("duration = 1.0005\nsample_rate = 1000.0\n");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("duration = 1.0005") && err.contains("1 s or 1.001 s"), "{err}");
}

#[test]
fn an_unwritable_out_is_refused_before_the_simulation() {
    // Root writes anywhere: a path under a regular file cannot be a directory
    // for anyone, and a read-only directory is tried where it bites.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    let o = hydroservo(&["run", "--preset", "open-loop-sine", "--out", file.join("sub").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perms = std::fs::metadata(&ro).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&ro, perms).unwrap();
    let writable_anyway = std::fs::write(ro.join("t"), "x").is_ok();
    let o = hydroservo(&["run", "--preset", "open-loop-sine", "--out", ro.to_str().unwrap()]);
    if writable_anyway {
        // Running as root: the directory is writable after all.
        assert!(o.status.success(), "{}", stderr(&o));
    } else {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("cannot write there"), "{}", stderr(&o));
    }
    // The probe leaves nothing behind.
    let left: Vec<_> = std::fs::read_dir(&ro).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name()).collect();
    assert!(left.iter().all(|n| !n.to_string_lossy().starts_with(".hydroservo-probe")), "{left:?}");
}

/// Designs that cannot work are refused with what caused them and what to
/// set instead, not run with a gain of 0, inf or NaN.
#[test]
fn impossible_designs_are_refused_naming_their_inputs() {
    // The gain-margin design on an undamped model: no gain leaves a margin.
    assert_bad(
        "[plant]\nkind = \"actuator\"\n[hss1.cylinder]\nviscous_friction = 0.0\nleakage = 0.0\ncoulomb_friction = 0.0\n",
        &["hss1.control.gain_margin = 2", "undamped", "set k_p instead", "viscous_friction"],
    );
    // A pole no sampled law can place.
    assert_bad(
        "[hss1.control]\nkind = \"flpc\"\npoles = [\"-1e200\", \"-100+40i\", \"-100-40i\"]\n",
        &["hss1.control.poles = \"-1e200\"", "Nyquist frequency pi f_s = 3141.592653589793 rad/s", "|p| = 1e200 rad/s"],
    );
    // An inertia that overflows the plant's model: the inputs of the mass are named.
    assert_bad(
        "[plant.arm]\ni1 = 1e300\n",
        &["hss1: the plant linearised at mid stroke is not finite", "equivalent mass 2.515767221649575e301 kg", "i1"],
    );
    // A law whose gains overflow: the design's inputs are named.
    assert_bad(
        "[hss1.control]\nkind = \"aflsc\"\n[hss1.control.model]\npiston_area = 1e-300\n",
        &[
            "hss1.control.kind = \"aflsc\": the design gives a^3(0) = inf",
            "hss1.control.model (mass = 679.1268298073403",
            "piston_area = 1e-300",
        ],
    );
    // The key the user set, not the default it overflowed.
    assert_bad(
        "[plant.arm]\nl1 = 1e300\n",
        &["plant.arm.l1 = 1e300", "default i1 = m1 l1^2 / 12", "give plant.arm.i1"],
    );
    // A mode too fast for the RK4 step diverged at 4 ms; now the step is named.
    assert_bad(
        "[plant]\nkind = \"actuator\"\nmass = 1e-3\n",
        &["integrator.substeps = 10: must be at least 795", "RK4 needs |lambda| h < 2.5", "dopri5"],
    );
}

#[test]
fn implausible_choices_are_refused() {
    assert_bad("[hss1.reference]\nperiod = 0.002\n", &["hss1.reference.period = 0.002", "Nyquist"]);
    assert_bad(
        "[plant]\nkind = \"actuator\"\n[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"sine\"\nfrequency = 600.0\n",
        &["hss1.control.frequency = 600: must be < 500 Hz", "Nyquist"],
    );
    assert_bad(
        "[plant]\nkind = \"actuator\"\n[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"chirp\"\nf1 = 500.0\n",
        &["hss1.control.f1 = 500: must be < 500 Hz"],
    );
    assert_bad(
        "[measurement]\nkind = \"laboratory\"\nposition_noise_um = 300000.0\n",
        &["measurement.position_noise_um = 300000: must be < the shortest stroke, 120000 um"],
    );
    assert_bad(
        "[[metrics.windows]]\nname = \"whole run\"\nstart = 1.0\n",
        &["metrics.windows[0].name = \"whole run\"", "the built-in window"],
    );
    assert_bad(
        "[[metrics.windows]]\nname = \"late\"\nstart = 1.0\n[[metrics.windows]]\nname = \"late\"\nstart = 2.0\n",
        &["metrics.windows[1].name = \"late\"", "another window, [1, 12] s"],
    );
    assert_bad(
        "[measurement]\nkind = \"laboratory\"\nfilter_cutoff_hz = 500.0\n",
        &["measurement.filter_cutoff_hz", "Nyquist"],
    );
}

/// Legal but suspicious: run, exit 0, a warning on stderr.
#[test]
fn suspicious_choices_run_with_a_warning() {
    let (code, err) =
        run_text("duration = 2.0\n[hss1.control]\nkind = \"flpc\"\npoles = [\"-900\", \"-100+40i\", \"-100-40i\"]\n");
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "warning: hss1.control.poles: a pole at |p| = 900 rad/s is faster than a tenth of the sample rate"
        ),
        "{err}"
    );
    assert!(err.contains("faster than the slowest hydraulic mode of the model (w_h = 198 rad/s"), "{err}");
    assert!(err.contains("warning: hss1: the valve command was saturated for"), "{err}");
    // The paper's own choices raise one each: FLPC's 150 rad/s poles pass
    // the slowest coupled mode near the ends of the stroke (139 rad/s),
    // though not the mode of each axis alone (198 rad/s).
    let o = hydroservo(&[
        "run",
        "--preset",
        "fig2-flpc-sim",
        "--out",
        tempfile::tempdir().unwrap().path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<String> = stderr(&o).lines().map(str::to_string).collect();
    assert_eq!(lines.len(), 2, "{lines:?}");
    for (line, axis) in lines.iter().zip(["hss1", "hss2"]) {
        assert!(
            line.starts_with(&format!(
                "warning: {axis}.control.poles: the fastest error pole, |p| = 150 rad/s, is faster than the slowest \
                 coupled hydraulic mode"
            )) && line.contains("(139.3 rad/s)"),
            "{line}"
        );
    }
}

/// Numbers in short form, no trailing space after a unitless key.
#[test]
fn messages_are_short_and_clean() {
    let (code, err) = run_text("[plant]\nkind = \"actuator\"\nmass = -1e-300\n");
    assert_eq!(code, 2);
    assert!(err.contains("plant.mass = -1e-300: must be in (0, 10000000] kg"), "{err}");
    let (code, err) = run_text("[hss1.valve]\nspool_dynamics = true\nspool_damping = -1e300\n");
    assert_eq!(code, 2);
    assert!(err.contains("hss1.valve.spool_damping = -1e300"), "{err}");
    for line in err.lines() {
        assert_eq!(line, line.trim_end(), "trailing space in {line:?}");
    }
}

/// A PID with every gain 0 never opens the valve: refused with exit 2,
/// naming the key, and nothing written.
#[test]
fn a_pid_without_gains_is_refused() {
    let (code, err) = run_text("[hss1.control]\nkind = \"pid\"\nk_p = 0.0\nk_i = 0.0\nk_d = 0.0\n");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("hss1.control.k_p = 0") && err.contains("every gain 0"), "{err}");
}

/// `show` prints built-in sweeps as well as scenarios, and names both
/// lists when it knows neither.
#[test]
fn show_prints_built_in_sweeps_too() {
    let o = hydroservo(&["show", "fig7-robustness"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("[sweep]"), "{}", stdout(&o));
    let o = hydroservo(&["show", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("scenarios: open-loop-sine") && stderr(&o).contains("sweeps: fig7-robustness"),
        "{}",
        stderr(&o)
    );
}

/// A reference step at or after the end of the run never happens: the run
/// goes ahead with a warning naming the key, its value and the duration.
#[test]
fn a_step_after_the_end_warns() {
    for kind in ["step", "smooth-step"] {
        let (code, err) = run_text(&format!(
            "duration = 1.0\n[hss1.reference]\nkind = \"{kind}\"\ninitial = 0.1\nfinal = 0.12\ntime = 1.5\n"
        ));
        assert_eq!(code, 0, "{err}");
        assert!(
            err.contains("warning: hss1.reference.time = 1.5: at or after the end of the run (duration = 1 s)"),
            "{kind}: {err}"
        );
    }
    let (code, err) =
        run_text("duration = 1.0\n[hss1.reference]\nkind = \"step\"\ninitial = 0.1\nfinal = 0.12\ntime = 0.5\n");
    assert_eq!(code, 0);
    assert!(!err.contains("hss1.reference.time"), "{err}");
}
