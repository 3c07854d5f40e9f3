//! The control kinds of `[hssN.control]`: each kind's raw table, and how it
//! becomes a library controller. The design itself (gains from poles, the
//! gain-margin design, the estimates of Eq. 27) lives in the library's
//! control laws; here are only the keys, their defaults and units.
//!
//! Adding a kind: its raw table with [`ControlTable`], one line in
//! [`CONTROL_KINDS`].

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, ProportionalGain};
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::open_loop::OpenLoop;
use hydroservo::control::pid::Pid;
use hydroservo::control::poles::{Complex, parse_pole};
use hydroservo::control::signal::Signal;
use hydroservo::control::{AxisModel, ControlLaw, Controller};
use hydroservo::error::{SimError, require_finite, require_in, short};
use hydroservo::plant::valve::Valve;

use super::document::Document;
use super::keys::{IN_BAR, IN_LPM, Keys, bad, kind_of, si, take};
use super::raw::{CylinderKeys, RawModel, ValveFlowKeys, raw_table, to_table};
use crate::error::{InputError, Res};

/// Everything a control kind's resolution needs to know about its axis.
pub struct AxisContext<'a> {
    /// `hssN.control`.
    pub key: String,
    /// The nominal model of the axis (the plant's values at mid stroke).
    pub model: AxisModel,
    /// Whether the axis has a reference.
    pub has_reference: bool,
    /// Directory that relative paths start from.
    pub base_dir: &'a Path,
    /// Duration of the run [s].
    pub duration: f64,
    /// Control sample rate [Hz].
    pub sample_rate: f64,
    /// Legal but suspicious choices, for stderr.
    pub warnings: &'a RefCell<Vec<String>>,
}

/// A control kind's raw table.
pub trait ControlTable: DeserializeOwned + Serialize + Default {
    /// Its `kind`.
    const KIND: &'static str;
    /// Fills the defaults, checks the ranges, designs the controller.
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller>;
}

/// A registered control kind.
pub struct ControlKind {
    /// Its `kind` in the file.
    pub name: &'static str,
    resolve: fn(&Document, &AxisContext) -> Res<(Controller, toml::Table)>,
}

impl ControlKind {
    const fn of<T: ControlTable>() -> Self {
        ControlKind { name: T::KIND, resolve: resolve_table::<T> }
    }
}

/// Every control kind, in the order messages list them.
pub const CONTROL_KINDS: &[ControlKind] = &[
    ControlKind { name: "open-loop", resolve: resolve_open_loop },
    ControlKind::of::<RawLinear>(),
    ControlKind::of::<RawFlpc>(),
    ControlKind::of::<RawFlsc>(),
    ControlKind::of::<RawAflsc>(),
    ControlKind::of::<RawPid>(),
];

fn resolve_table<T: ControlTable>(doc: &Document, ctx: &AxisContext) -> Res<(Controller, toml::Table)> {
    let mut raw: T = doc.table(&ctx.key, &format!("control kind {:?}", T::KIND))?;
    let controller = raw.design(ctx)?;
    check_design(ctx, T::KIND, &raw, &controller)?;
    let mut table = toml::Table::new();
    table.insert("kind".into(), T::KIND.into());
    table.extend(to_table(&raw));
    Ok((controller, table))
}

/// Every designed quantity must be a finite number: an input far outside
/// what a drive has (poles of -1e200, an inertia of 1e300) can pass its own
/// range check and still overflow a gain. The message names the quantity
/// and the inputs it comes from.
fn check_design<T: ControlTable>(ctx: &AxisContext, kind: &str, raw: &T, controller: &Controller) -> Res<()> {
    let Some(p) = controller.parameters().into_iter().find(|p| !p.value.is_finite()) else {
        return Ok(());
    };
    let table = to_table(raw);
    let given: Vec<String> = table
        .iter()
        .filter(|(k, _)| *k != "kind" && *k != "model")
        .map(|(k, v)| format!("{}.{k} = {}", ctx.key, v.to_string().trim()))
        .collect();
    // The model as resolved: the nominal plant with the user's overrides.
    let model = match table.get("model").and_then(|m| m.as_table()) {
        Some(m) => format!(
            "the controller's model {}.model ({})",
            ctx.key,
            m.iter().map(|(k, v)| format!("{k} = {}", v.to_string().trim())).collect::<Vec<_>>().join(", ")
        ),
        None => model_inputs(&ctx.key, &ctx.model),
    };
    Err(InputError::Message(format!(
        "{}.kind = {kind:?}: the design gives {} = {}, not a finite number; it comes from {}{}: \
         bring them to the size of a real drive",
        ctx.key,
        p.name,
        p.value,
        if given.is_empty() { String::new() } else { format!("{} and ", given.join(", ")) },
        model,
    )))
}

/// The controller's model, with the keys that set each of its values.
fn model_inputs(key: &str, m: &AxisModel) -> String {
    let c = &m.cylinder;
    format!(
        "the controller's model {key}.model (area_a = {} m², area_b = {} m², bulk_modulus = {} Pa, \
         leakage = {} m³/(s Pa), viscous_friction = {} N s/m, mass = {} kg, the valve's k_v = {} m³/(s √Pa) \
         from rated_flow_lpm and rated_drop_bar)",
        short(c.area_a),
        short(c.area_b),
        short(c.bulk_modulus),
        short(c.leakage),
        short(m.viscous),
        short(m.mass),
        short(m.valve.k_v()),
    )
}

/// The controller of one axis and its resolved table.
pub fn resolve(doc: &Document, ctx: &AxisContext) -> Res<(Controller, toml::Table)> {
    let default_kind = if ctx.has_reference { "linear" } else { "open-loop" };
    let names: Vec<&str> = CONTROL_KINDS.iter().map(|k| k.name).collect();
    let kind = kind_of(doc, &ctx.key, "kind", default_kind, &names)?;
    if kind != "open-loop" && !ctx.has_reference {
        return Err(InputError::Message(format!(
            "{}.kind = {kind:?} tracks a reference, but the axis's reference.kind is \"none\"",
            ctx.key
        )));
    }
    let entry = CONTROL_KINDS.iter().find(|k| k.name == kind).expect("kind_of checked the name");
    (entry.resolve)(doc, ctx)
}

/// Default poles: model.md section 6's simulation scenarios.
const FLPC_POLES: [&str; 3] = ["-150", "-100+40i", "-100-40i"];
const FLSC_POLES: [&str; 2] = ["-100+40i", "-100-40i"];
/// Default pressure feedback lambda [m/(s Pa)] (model.md section 4).
const LAMBDA: f64 = 1e-8;
/// Default adaptation gains (model.md section 6's starting point).
const GAMMA: [f64; 3] = [10.0, 1000.0, 1000.0];

/// Parses the poles at `key`, `default` when absent. A sampled law cannot
/// place a pole above the Nyquist frequency `pi f_s` [rad/s]: such a pole
/// is refused. Poles faster than a tenth of the sample rate, or than the
/// slowest hydraulic mode of the model (where the law must cancel the
/// resonance exactly), get a warning.
fn poles(key: &str, slot: &mut Option<Vec<String>>, default: &[&str], ctx: &AxisContext) -> Res<Vec<Complex<f64>>> {
    let texts = take(slot, default.iter().map(|p| p.to_string()).collect());
    let sample_rate = ctx.sample_rate;
    let nyquist = std::f64::consts::PI * sample_rate;
    let poles: Vec<Complex<f64>> = texts
        .iter()
        .map(|p| {
            let pole = parse_pole(p).ok_or_else(|| {
                bad(key, format!("{p:?}"), "a pole written like \"-150\", \"-100+40i\" or \"-100-40i\"")
            })?;
            if pole.norm() >= nyquist {
                return Err(bad(
                    key,
                    format!("{p:?}"),
                    format!(
                        "poles slower than the Nyquist frequency pi f_s = {} rad/s of sample_rate = {sample_rate} Hz \
                         (|p| = {} rad/s)",
                        short(nyquist),
                        short(pole.norm())
                    ),
                ));
            }
            Ok(pole)
        })
        .collect::<Res<_>>()?;
    let fastest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let tenth = 0.2 * std::f64::consts::PI * sample_rate;
    let mut warnings = ctx.warnings.borrow_mut();
    if fastest > tenth {
        warnings.push(format!(
            "{key}: a pole at |p| = {} rad/s is faster than a tenth of the sample rate (2 pi f_s / 10 = {} rad/s): \
             the sampled law lags the continuous design it was placed for",
            short(fastest),
            short(tenth.round())
        ));
    }
    let c = &ctx.model.cylinder;
    let (slowest, at) = (1..20)
        .map(|k| {
            let x = c.stroke * k as f64 / 20.0;
            (LinearisedAxis::at(&ctx.model, x).natural_frequency(), x)
        })
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    if fastest > slowest {
        warnings.push(format!(
            "{key}: a pole at |p| = {} rad/s is faster than the slowest hydraulic mode of the model \
             (w_h = {} rad/s at x_p = {} m): the law must then cancel the resonance exactly, which a model error spoils",
            short(fastest),
            short(slowest.round()),
            short(at)
        ));
    }
    Ok(poles)
}

/// Three gains, one per estimate.
fn triple(key: &str, slot: &mut Option<Vec<f64>>, default: [f64; 3]) -> Res<[f64; 3]> {
    let v = take(slot, default.to_vec());
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| bad(key, format!("{v:?}"), "a list of 3 gains, for a^1, a^2, a^3"))
}

/// The controller's model: the nominal plant values unless overridden.
fn resolve_model(key: &str, slot: &mut Option<RawModel>, nominal: &AxisModel) -> Res<AxisModel> {
    let m = slot.get_or_insert_with(Default::default);
    let k = Keys(key);
    let cylinder = k.cylinder(m.cylinder_keys(), &nominal.cylinder)?;
    let supply = k.supply(&mut m.supply_pressure_bar, &mut m.tank_pressure_bar, &nominal.supply)?;
    // The rated flow defaults to the nominal valve coefficient at the rated drop.
    let rated_drop = k.positive("rated_drop_bar", &mut m.rated_drop_bar, nominal.valve.params.rated_drop, IN_BAR)?;
    k.positive("rated_flow_lpm", &mut m.rated_flow_lpm, nominal.valve.k_v() * rated_drop.sqrt(), IN_LPM)?;
    let flow = k.valve_flow(m.valve_flow_keys(), &nominal.valve.params, &supply)?;
    Ok(AxisModel {
        cylinder,
        valve: Valve::new(flow),
        supply,
        mass: k.positive("mass", &mut m.mass, nominal.mass, si("kg"))?,
        viscous: k.non_negative("viscous_friction", &mut m.viscous_friction, nominal.viscous, si("N s/m"))?,
        load_force: k.finite("load_force", &mut m.load_force, nominal.load_force, si("N"))?,
    })
}

raw_table!(
    /// `kind = "linear"`.
    RawLinear [] {
        pub kind: Option<String>,
        pub gain_margin: Option<f64>,
        /// [1/m]
        pub k_p: Option<f64>,
        pub velocity_feedforward: Option<bool>,
        pub model: Option<RawModel>,
    }
);

impl ControlTable for RawLinear {
    const KIND: &'static str = "linear";
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller> {
        let key = &ctx.key;
        let model = resolve_model(&format!("{key}.model"), &mut self.model, &ctx.model)?;
        let gain = match (self.k_p, self.gain_margin) {
            (Some(_), Some(_)) => {
                return Err(InputError::Message(format!("{key}: give either k_p or gain_margin, not both")));
            }
            (Some(k_p), None) => ProportionalGain::Fixed(k_p),
            (None, gm) => ProportionalGain::GainMargin(take(&mut self.gain_margin, gm.unwrap_or(2.0))),
        };
        let ff = take(&mut self.velocity_feedforward, true);
        let linear = Linear::design(key, &model, gain, ff).map_err(|e| match e {
            SimError::InvalidParameter { key: k, value, allowed } => SimError::InvalidParameter {
                key: k,
                value,
                allowed: format!("{allowed}; {}", model_inputs(key, &model)),
            },
            other => other,
        })?;
        Ok(linear.into())
    }
}

raw_table!(
    /// `kind = "flpc"`.
    RawFlpc [] {
        pub kind: Option<String>,
        pub poles: Option<Vec<String>>,
        pub model: Option<RawModel>,
    }
);

impl ControlTable for RawFlpc {
    const KIND: &'static str = "flpc";
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller> {
        let key = format!("{}.poles", ctx.key);
        let poles = poles(&key, &mut self.poles, &FLPC_POLES, ctx)?;
        let model = resolve_model(&format!("{}.model", ctx.key), &mut self.model, &ctx.model)?;
        Ok(Flpc::design(&key, model, &poles)?.into())
    }
}

raw_table!(
    /// `kind = "flsc"`.
    RawFlsc [] {
        pub kind: Option<String>,
        pub poles: Option<Vec<String>>,
        /// [m/(s Pa)]
        pub lambda: Option<f64>,
        pub model: Option<RawModel>,
    }
);

/// The FLSC law of FLSC and AFLSC, from their shared keys.
fn flsc_law(
    ctx: &AxisContext,
    poles_slot: &mut Option<Vec<String>>,
    lambda: &mut Option<f64>,
    model: &mut Option<RawModel>,
) -> Res<FlscLaw> {
    let poles = poles(&format!("{}.poles", ctx.key), poles_slot, &FLSC_POLES, ctx)?;
    let lambda = take(lambda, LAMBDA);
    let model = resolve_model(&format!("{}.model", ctx.key), model, &ctx.model)?;
    Ok(FlscLaw::design(&ctx.key, model, &poles, lambda)?)
}

impl ControlTable for RawFlsc {
    const KIND: &'static str = "flsc";
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller> {
        Ok(Flsc::new(flsc_law(ctx, &mut self.poles, &mut self.lambda, &mut self.model)?).into())
    }
}

raw_table!(
    /// `kind = "aflsc"`.
    RawAflsc [] {
        pub kind: Option<String>,
        pub poles: Option<Vec<String>>,
        /// [m/(s Pa)]
        pub lambda: Option<f64>,
        pub gamma: Option<Vec<f64>>,
        pub alpha: Option<Vec<f64>>,
        /// sigma-modification [1/s], beyond the paper
        pub sigma: Option<Vec<f64>>,
        /// projection bounds, beyond the paper
        pub a_min: Option<Vec<f64>>,
        pub a_max: Option<Vec<f64>>,
        pub model: Option<RawModel>,
    }
);

impl ControlTable for RawAflsc {
    const KIND: &'static str = "aflsc";
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller> {
        let law = flsc_law(ctx, &mut self.poles, &mut self.lambda, &mut self.model)?;
        let gamma = triple(&format!("{}.gamma", ctx.key), &mut self.gamma, GAMMA)?;
        let alpha = triple(&format!("{}.alpha", ctx.key), &mut self.alpha, [0.0; 3])?;
        let sigma = triple(&format!("{}.sigma", ctx.key), &mut self.sigma, [0.0; 3])?;
        let bounds = match (self.a_min.take(), self.a_max.take()) {
            (None, None) => None,
            (Some(lo), Some(hi)) => {
                let lo = triple(&format!("{}.a_min", ctx.key), &mut Some(lo), [0.0; 3])?;
                let hi = triple(&format!("{}.a_max", ctx.key), &mut Some(hi), [0.0; 3])?;
                (self.a_min, self.a_max) = (Some(lo.to_vec()), Some(hi.to_vec()));
                Some((lo, hi))
            }
            _ => {
                return Err(InputError::Message(format!("{}: give both a_min and a_max, or neither", ctx.key)));
            }
        };
        Ok(Aflsc::design(&ctx.key, law, gamma, alpha)?.bounded(&ctx.key, sigma, bounds)?.into())
    }
}

raw_table!(
    /// `kind = "pid"`.
    RawPid [] {
        pub kind: Option<String>,
        /// [1/m]
        pub k_p: Option<f64>,
        /// [1/(m s)]
        pub k_i: Option<f64>,
        /// [s/m]
        pub k_d: Option<f64>,
        /// [s]
        pub derivative_filter: Option<f64>,
        pub anti_windup: Option<bool>,
    }
);

impl ControlTable for RawPid {
    const KIND: &'static str = "pid";
    fn design(&mut self, ctx: &AxisContext) -> Res<Controller> {
        // No default gain: a stable K_p depends on the axis (the linear
        // baseline's margin-2 gain is 4.2 /m on HSS 1, 40 /m suits the
        // single-rod preset), so it must be set.
        let k_p = self.k_p.ok_or_else(|| {
            InputError::Message(format!(
                "{}.k_p is missing: the proportional gain of kind \"pid\" (1/m; the linear kind's gain_margin design gives a stable one)",
                ctx.key
            ))
        })?;
        let k_i = take(&mut self.k_i, 0.0);
        let k_d = take(&mut self.k_d, 0.0);
        let t_f = take(&mut self.derivative_filter, 0.0);
        let anti_windup = take(&mut self.anti_windup, true);
        Ok(Pid::design(&ctx.key, k_p, k_i, k_d, t_f, anti_windup)?.into())
    }
}

// ------------------------------------------------------------ open loop
//
// `kind = "open-loop"` has a second kind, `signal`, with its own keys.

/// An open-loop signal's raw table.
trait SignalTable: DeserializeOwned + Serialize + Default {
    const SIGNAL: &'static str;
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal>;
}

fn resolve_open_loop(doc: &Document, ctx: &AxisContext) -> Res<(Controller, toml::Table)> {
    let names = ["constant", "step", "sine", "chirp", "csv"];
    let signal = kind_of(doc, &ctx.key, "signal", "constant", &names)?;
    let (signal, raw) = match signal.as_str() {
        "constant" => resolve_signal::<RawConstant>(doc, ctx),
        "step" => resolve_signal::<RawStep>(doc, ctx),
        "sine" => resolve_signal::<RawSine>(doc, ctx),
        "chirp" => resolve_signal::<RawChirp>(doc, ctx),
        _ => resolve_signal::<RawCsvSignal>(doc, ctx),
    }?;
    let mut table = toml::Table::new();
    table.insert("kind".into(), "open-loop".into());
    table.extend(raw);
    Ok((OpenLoop { signal }.into(), table))
}

fn resolve_signal<T: SignalTable>(doc: &Document, ctx: &AxisContext) -> Res<(Signal, toml::Table)> {
    let mut raw: T = doc.table(&ctx.key, &format!("signal {:?}", T::SIGNAL))?;
    let signal = raw.signal(ctx)?;
    let mut table = toml::Table::new();
    table.insert("signal".into(), T::SIGNAL.into());
    table.extend(to_table(&raw));
    Ok((signal, table))
}

/// A normalised spool command in [-1, 1].
fn command(k: &Keys, name: &str, slot: &mut Option<f64>, default: f64) -> Res<f64> {
    k.within(name, slot, default, -1.0, 1.0, si("(normalised spool command)"))
}

raw_table!(
    /// `signal = "constant"`.
    RawConstant [] {
        pub kind: Option<String>,
        pub signal: Option<String>,
        pub value: Option<f64>,
    }
);

impl SignalTable for RawConstant {
    const SIGNAL: &'static str = "constant";
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal> {
        Ok(Signal::Constant { value: command(&Keys(&ctx.key), "value", &mut self.value, 0.0)? })
    }
}

raw_table!(
    /// `signal = "step"`.
    RawStep [] {
        pub kind: Option<String>,
        pub signal: Option<String>,
        /// [s]
        pub time: Option<f64>,
        pub initial: Option<f64>,
        #[serde(rename = "final")]
        pub final_value: Option<f64>,
    }
);

impl SignalTable for RawStep {
    const SIGNAL: &'static str = "step";
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal> {
        let k = Keys(&ctx.key);
        Ok(Signal::Step {
            time: k.finite("time", &mut self.time, 0.0, si("s"))?,
            initial: command(&k, "initial", &mut self.initial, 0.0)?,
            final_value: command(&k, "final", &mut self.final_value, 0.1)?,
        })
    }
}

raw_table!(
    /// `signal = "sine"`.
    RawSine [] {
        pub kind: Option<String>,
        pub signal: Option<String>,
        pub amplitude: Option<f64>,
        /// [Hz]
        pub frequency: Option<f64>,
        /// [deg]
        pub phase_deg: Option<f64>,
        pub offset: Option<f64>,
    }
);

impl SignalTable for RawSine {
    const SIGNAL: &'static str = "sine";
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal> {
        let k = Keys(&ctx.key);
        Ok(Signal::Sine {
            amplitude: command(&k, "amplitude", &mut self.amplitude, 0.1)?,
            frequency: below_nyquist(
                &k,
                "frequency",
                k.non_negative("frequency", &mut self.frequency, 1.0, si("Hz"))?,
                ctx,
            )?,
            phase: k.finite("phase_deg", &mut self.phase_deg, 0.0, si("deg"))?.to_radians(),
            offset: command(&k, "offset", &mut self.offset, 0.0)?,
        })
    }
}

/// `f` [Hz] if it lies below the Nyquist frequency of the sample rate: a
/// signal above it is sampled as a slower one.
fn below_nyquist(k: &Keys, name: &str, f: f64, ctx: &AxisContext) -> Res<f64> {
    let nyquist = 0.5 * ctx.sample_rate;
    if f >= nyquist {
        return Err(bad(
            &k.key(name),
            f,
            format!(
                "< {nyquist} Hz, the Nyquist frequency of sample_rate = {} Hz (a faster signal aliases)",
                ctx.sample_rate
            ),
        ));
    }
    Ok(f)
}

raw_table!(
    /// `signal = "chirp"`.
    RawChirp [] {
        pub kind: Option<String>,
        pub signal: Option<String>,
        pub amplitude: Option<f64>,
        /// [Hz]
        pub f0: Option<f64>,
        /// [Hz]
        pub f1: Option<f64>,
        /// [s]
        pub sweep_time: Option<f64>,
        pub offset: Option<f64>,
    }
);

impl SignalTable for RawChirp {
    const SIGNAL: &'static str = "chirp";
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal> {
        let k = Keys(&ctx.key);
        Ok(Signal::Chirp {
            amplitude: command(&k, "amplitude", &mut self.amplitude, 0.1)?,
            f0: below_nyquist(&k, "f0", k.non_negative("f0", &mut self.f0, 0.1, si("Hz"))?, ctx)?,
            f1: below_nyquist(&k, "f1", k.non_negative("f1", &mut self.f1, 10.0, si("Hz"))?, ctx)?,
            duration: k.positive("sweep_time", &mut self.sweep_time, ctx.duration, si("s"))?,
            offset: command(&k, "offset", &mut self.offset, 0.0)?,
        })
    }
}

raw_table!(
    /// `signal = "csv"`.
    RawCsvSignal [] {
        pub kind: Option<String>,
        pub signal: Option<String>,
        /// Rows `t, u`, path relative to the scenario file.
        pub file: Option<String>,
    }
);

impl SignalTable for RawCsvSignal {
    const SIGNAL: &'static str = "csv";
    fn signal(&mut self, ctx: &AxisContext) -> Res<Signal> {
        let key = format!("{}.file", ctx.key);
        let file = self
            .file
            .clone()
            .ok_or_else(|| InputError::Message(format!("{key} is missing: the CSV file of (t, u) rows")))?;
        let path = ctx.base_dir.join(&file);
        let (t, u) = read_signal_csv(&path, &key)?;
        // The resolved scenario names the file absolutely, so that it reruns
        // from wherever it is saved.
        if let Ok(absolute) = std::fs::canonicalize(&path) {
            self.file = Some(absolute.to_string_lossy().into_owned());
        }
        Ok(Signal::Table { t, u })
    }
}

/// Reads a CSV of `(t [s], u [-])` rows; a header row is allowed.
fn read_signal_csv(path: &PathBuf, key: &str) -> Res<(Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::Message(format!("{key}: cannot read {}: {e}", path.display())))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let (mut t, mut u) = (Vec::new(), Vec::new());
    for (line, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| InputError::Message(format!("{}: {e}", path.display())))?;
        let at = |i: usize| rec.get(i).map(str::parse::<f64>);
        match (at(0), at(1)) {
            (Some(Ok(ti)), Some(Ok(ui))) => {
                let loc = format!("{}, row {}", path.display(), line + 1);
                require_finite(&format!("{loc}: t"), ti, "s")?;
                require_in(&format!("{loc}: u"), ui, -1.0, 1.0, "")?;
                if let Some(&last) = t.last()
                    && ti <= last
                {
                    return Err(bad(&format!("{loc}: t"), ti, format!("> {last} s (times strictly increasing)")));
                }
                t.push(ti);
                u.push(ui);
            }
            _ if line == 0 => {} // header
            _ => {
                return Err(InputError::Message(format!(
                    "{}, row {}: expected two numbers `t, u`",
                    path.display(),
                    line + 1
                )));
            }
        }
    }
    if t.is_empty() {
        return Err(InputError::Message(format!("{key}: {} holds no (t, u) rows", path.display())));
    }
    Ok((t, u))
}
