//! `[axis.NAME.control]`: the control kinds, one registry entry each, and what
//! every design must give (finite gains, a reference to track).
//!
//! Adding a kind: its keys and its resolve function (in [`super::laws`] or
//! a file of its own), one entry in [`CONTROL_KINDS`].

use hydroservo::control::{AxisModel, ControlLaw, Controller};

use super::checks::design_warnings;
use super::context::{AxisContext, model_inputs};
use super::laws::{self, AFLSC, FLPC, FLSC, LINEAR, PID};
use super::open_loop::{self, SIGNAL_KINDS};
use crate::error::{InputError, Res};
use crate::scenario::keys::{DefaultValue::Computed, Key, KindSpec, Kinds, TableSpec};
use crate::scenario::table::Table;

/// Designs a controller from its table; the second kind, if it has one.
pub type ControlKind = fn(&mut Table, &AxisContext, Option<&str>) -> Res<Controller>;

/// A closed-loop kind: its name, what it is, its keys and its design.
macro_rules! kind {
    ($name:expr, $doc:expr, $keys:expr, $resolve:expr $(,)?) => {
        KindSpec {
            name: $name,
            spec: TableSpec { path: "axis.NAME.control", defaults: None, doc: $doc, groups: &[$keys] },
            sub: None,
            resolve: $resolve,
        }
    };
}

/// Every control kind, in the order messages list them.
pub static CONTROL_KINDS: Kinds<ControlKind> = Kinds {
    choose: Key::text("kind", Computed("\"linear\" with a reference, \"open-loop\" without"), "the axis's control law"),
    what: "control kind",
    kinds: &[
        KindSpec {
            name: "open-loop",
            spec: TableSpec {
                path: "axis.NAME.control",
                defaults: None,
                doc: "a valve command u(t) of time alone",
                groups: &[],
            },
            sub: Some(&SIGNAL_KINDS),
            resolve: open_loop::open_loop,
        },
        kind!(
            "linear",
            "P on the position error with velocity feed-forward, K_p from a gain margin at mid stroke",
            LINEAR,
            laws::linear
        ),
        kind!("flpc", "feedback linearisation with the pressure dynamics (paper section 3.1)", FLPC, laws::flpc),
        kind!(
            "flsc",
            "feedback linearisation of the velocity, pressures neglected (paper section 3.2)",
            FLSC,
            laws::flsc
        ),
        kind!("aflsc", "FLSC with three adapted estimates (paper section 3.3)", AFLSC, laws::aflsc),
        kind!("pid", "PID with a filtered derivative and anti-windup", PID, laws::pid),
    ],
};

/// The controller of one axis from its table `[axis.NAME.control]` in the axis
/// table `axis`, and its kind; the resolved table goes back into `axis`.
pub fn resolve(axis: &mut Table, ctx: &AxisContext) -> Res<(Controller, &'static str)> {
    let default_kind = if ctx.has_reference { "linear" } else { "open-loop" };
    let (mut t, kind, sub) = axis.kind_table("control", &CONTROL_KINDS, default_kind)?;
    if kind.name != "open-loop" && !ctx.has_reference {
        return Err(InputError::Message(format!(
            "{}.kind = {:?} tracks a reference, but the axis's reference.kind is \"none\"",
            t.path(),
            kind.name
        )));
    }
    let controller = (kind.resolve)(&mut t, ctx, sub)?;
    let key = t.path().to_string();
    ctx.warnings.borrow_mut().extend(design_warnings(&key, &controller, &ctx.model, ctx.sample_rate));
    let resolved = t.finish();
    check_design(&key, kind.name, &resolved, &controller, &ctx.model)?;
    axis.put_resolved("control", resolved);
    Ok((controller, kind.name))
}

/// Every designed quantity must be a finite number: an input far outside
/// what a drive has (poles of -1e200, an inertia of 1e300) can pass its own
/// range check and still overflow a gain. The message names the quantity
/// and the inputs it comes from.
fn check_design(key: &str, kind: &str, table: &toml::Table, controller: &Controller, nominal: &AxisModel) -> Res<()> {
    let Some(p) = controller.parameters().into_iter().find(|p| !p.value.is_finite()) else {
        return Ok(());
    };
    let given: Vec<String> = table
        .iter()
        .filter(|(k, _)| *k != "kind" && *k != "model")
        .map(|(k, v)| format!("{key}.{k} = {}", v.to_string().trim()))
        .collect();
    // The model as resolved: the nominal plant with the user's overrides.
    let model = match table.get("model").and_then(|m| m.as_table()) {
        Some(m) => format!(
            "the controller's model {key}.model ({})",
            m.iter().map(|(k, v)| format!("{k} = {}", v.to_string().trim())).collect::<Vec<_>>().join(", ")
        ),
        None => model_inputs(key, nominal),
    };
    Err(InputError::Message(format!(
        "{key}.kind = {kind:?}: the design gives {} = {}, not a finite number; it comes from {}{}: \
         bring them to the size of a real drive",
        p.name,
        p.value,
        if given.is_empty() { String::new() } else { format!("{} and ", given.join(", ")) },
        model,
    )))
}
