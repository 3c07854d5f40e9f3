//! The scenario file as written: plain structs of optional values, one per
//! table, every one `deny_unknown_fields`. Parsing checks syntax, types and
//! key names only; [`super::resolve`] fills the defaults and checks ranges.
//!
//! A table with a `kind` (`[plant]`, `[measurement]`, `[integrator]`,
//! `[hssN.reference]`, `[hssN.control]`) has one struct per kind: its
//! `kind` is read first, then the table is deserialized into that kind's
//! struct, so that a key of another kind is refused with its line and
//! column. Here such tables are held as plain TOML tables and written back
//! from the resolved kind struct.
//!
//! Key groups that appear in several tables (the cylinder, the valve's flow
//! law, the supply) are declared once, by the `raw_table!` macro.

use serde::Serialize;

/// Declares a raw table: optional fields, `deny_unknown_fields`, `default`.
/// Shared key groups are named in brackets before the table's own fields:
/// `cylinder` (geometry and fluid), `valve_flow` (the flow law's ratings),
/// `supply` (supply and tank pressures).
macro_rules! raw_table {
    ($(#[$meta:meta])* $name:ident [$($group:ident),*] { $($body:tt)* }) => {
        raw_table!(@munch [$(#[$meta])*] $name [$($group),*] [$($body)*] []);
    };
    (@munch $m:tt $name:ident [cylinder $(, $rest:ident)*] [$($acc:tt)*] [$($impls:tt)*]) => {
        raw_table!(@munch $m $name [$($rest),*] [$($acc)*
            /// Piston area of a double-rod cylinder [m^2].
            pub piston_area: Option<f64>,
            /// Cap-side piston area A_A [m^2].
            pub area_a: Option<f64>,
            /// Rod-side annulus area A_B [m^2].
            pub area_b: Option<f64>,
            /// Bore D [m]: A_A = pi D^2 / 4.
            pub bore_diameter: Option<f64>,
            /// Rod d [m]: A_B = pi (D^2 - d^2) / 4.
            pub rod_diameter: Option<f64>,
            /// [m]
            pub stroke: Option<f64>,
            /// [m^3]
            pub dead_volume_a: Option<f64>,
            /// [m^3]
            pub dead_volume_b: Option<f64>,
            /// [Pa]
            pub bulk_modulus: Option<f64>,
            /// [m^3/(s Pa)]
            pub leakage: Option<f64>,
        ] [$($impls)*
            impl $crate::scenario::raw::CylinderKeys for $name {
                fn cylinder_keys(&mut self) -> $crate::scenario::raw::CylinderSlots<'_> {
                    $crate::scenario::raw::CylinderSlots {
                        piston_area: &mut self.piston_area,
                        area_a: &mut self.area_a,
                        area_b: &mut self.area_b,
                        bore_diameter: &mut self.bore_diameter,
                        rod_diameter: &mut self.rod_diameter,
                        stroke: &mut self.stroke,
                        dead_volume_a: &mut self.dead_volume_a,
                        dead_volume_b: &mut self.dead_volume_b,
                        bulk_modulus: &mut self.bulk_modulus,
                        leakage: &mut self.leakage,
                    }
                }
            }
        ]);
    };
    (@munch $m:tt $name:ident [valve_flow $(, $rest:ident)*] [$($acc:tt)*] [$($impls:tt)*]) => {
        raw_table!(@munch $m $name [$($rest),*] [$($acc)*
            /// [L/min]
            pub rated_flow_lpm: Option<f64>,
            /// [bar]
            pub rated_drop_bar: Option<f64>,
            /// [bar]
            pub transition_pressure_bar: Option<f64>,
            /// Fraction of spool travel, > 0 overlap, < 0 underlap.
            pub lap: Option<f64>,
        ] [$($impls)*
            impl $crate::scenario::raw::ValveFlowKeys for $name {
                fn valve_flow_keys(&mut self) -> $crate::scenario::raw::ValveFlowSlots<'_> {
                    $crate::scenario::raw::ValveFlowSlots {
                        rated_flow_lpm: &mut self.rated_flow_lpm,
                        rated_drop_bar: &mut self.rated_drop_bar,
                        transition_pressure_bar: &mut self.transition_pressure_bar,
                        lap: &mut self.lap,
                    }
                }
            }
        ]);
    };
    (@munch $m:tt $name:ident [supply $(, $rest:ident)*] [$($acc:tt)*] [$($impls:tt)*]) => {
        raw_table!(@munch $m $name [$($rest),*] [$($acc)*
            /// [bar]
            pub supply_pressure_bar: Option<f64>,
            /// [bar]
            pub tank_pressure_bar: Option<f64>,
        ] [$($impls)*]);
    };
    (@munch [$(#[$meta:meta])*] $name:ident [] [$($acc:tt)*] [$($impls:tt)*]) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Default, PartialEq, serde::Deserialize, serde::Serialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name { $($acc)* }
        $($impls)*
    };
}

/// The cylinder keys of a table, by reference.
pub struct CylinderSlots<'a> {
    pub piston_area: &'a mut Option<f64>,
    pub area_a: &'a mut Option<f64>,
    pub area_b: &'a mut Option<f64>,
    pub bore_diameter: &'a mut Option<f64>,
    pub rod_diameter: &'a mut Option<f64>,
    pub stroke: &'a mut Option<f64>,
    pub dead_volume_a: &'a mut Option<f64>,
    pub dead_volume_b: &'a mut Option<f64>,
    pub bulk_modulus: &'a mut Option<f64>,
    pub leakage: &'a mut Option<f64>,
}

/// A table with the `cylinder` key group.
pub trait CylinderKeys {
    /// Its cylinder keys.
    fn cylinder_keys(&mut self) -> CylinderSlots<'_>;
}

/// The valve flow-law keys of a table, by reference.
pub struct ValveFlowSlots<'a> {
    pub rated_flow_lpm: &'a mut Option<f64>,
    pub rated_drop_bar: &'a mut Option<f64>,
    pub transition_pressure_bar: &'a mut Option<f64>,
    pub lap: &'a mut Option<f64>,
}

/// A table with the `valve_flow` key group.
pub trait ValveFlowKeys {
    /// Its valve flow-law keys.
    fn valve_flow_keys(&mut self) -> ValveFlowSlots<'_>;
}

pub(crate) use raw_table;

raw_table!(
    /// A scenario file. Tables with a `kind` stay plain tables here.
    RawScenario [] {
        pub name: Option<String>,
        pub description: Option<String>,
        /// [s]
        pub duration: Option<f64>,
        /// [Hz]
        pub sample_rate: Option<f64>,
        /// Every how many samples `trajectory.csv` gets a row (and the last).
        pub record_every: Option<i64>,
        pub seed: Option<i64>,
        pub integrator: Option<toml::Table>,
        pub plant: Option<toml::Table>,
        pub measurement: Option<toml::Table>,
        pub metrics: Option<RawMetrics>,
        pub hss1: Option<RawAxis>,
        pub hss2: Option<RawAxis>,
    }
);

raw_table!(
    /// `[hssN]`: one cylinder, its valve, mount, reference and controller.
    RawAxis [] {
        /// Piston position at t = 0 [m]
        pub initial_position: Option<f64>,
        pub cylinder: Option<RawCylinder>,
        pub valve: Option<RawValve>,
        pub mount: Option<RawMount>,
        pub reference: Option<toml::Table>,
        pub control: Option<toml::Table>,
    }
);

raw_table!(
    /// `[hssN.cylinder]`: geometry, fluid, friction, end stops.
    RawCylinder [cylinder] {
        /// [N s/m]
        pub viscous_friction: Option<f64>,
        /// [N]
        pub coulomb_friction: Option<f64>,
        /// [m/s]
        pub coulomb_velocity: Option<f64>,
        /// [N/m]
        pub end_stop_stiffness: Option<f64>,
        /// [N s/m]
        pub end_stop_damping: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.valve]`: flow law and spool dynamics.
    RawValve [valve_flow] {
        pub spool_dynamics: Option<bool>,
        /// [Hz]
        pub spool_frequency_hz: Option<f64>,
        pub spool_damping: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.mount]` (robot only).
    RawMount [] {
        /// [m]
        pub a: Option<f64>,
        /// [m]
        pub b: Option<f64>,
        /// [deg]
        pub phi_deg: Option<f64>,
        /// [m]
        pub l_min: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.control.model]`: the controller's own estimates.
    RawModel [cylinder, valve_flow, supply] {
        /// [kg]
        pub mass: Option<f64>,
        /// [N s/m]
        pub viscous_friction: Option<f64>,
        /// [N]
        pub load_force: Option<f64>,
    }
);

raw_table!(
    /// `[plant]` of kind `"robot"`.
    RawRobotPlant [supply] {
        pub kind: Option<String>,
        pub arm: Option<RawArm>,
        pub payload_steps: Option<Vec<RawPayloadStep>>,
    }
);

raw_table!(
    /// `[plant]` of kind `"actuator"`.
    RawActuatorPlant [supply] {
        pub kind: Option<String>,
        /// [kg]
        pub mass: Option<f64>,
        /// [N]
        pub load_force: Option<f64>,
        /// [N/m]
        pub spring_stiffness: Option<f64>,
        /// [N]
        pub spring_preload: Option<f64>,
    }
);

raw_table!(
    /// `[plant.arm]`.
    RawArm [] {
        pub l1: Option<f64>,
        pub l2: Option<f64>,
        pub m1: Option<f64>,
        pub m2: Option<f64>,
        pub lc1: Option<f64>,
        pub lc2: Option<f64>,
        pub i1: Option<f64>,
        pub i2: Option<f64>,
        pub gravity: Option<f64>,
        pub payload: Option<f64>,
    }
);

raw_table!(
    /// `[[plant.payload_steps]]`.
    RawPayloadStep [] {
        pub time: Option<f64>,
        pub mass: Option<f64>,
    }
);

raw_table!(
    /// `[measurement]` of kind `"ideal"`.
    RawIdealSensors [] {
        pub kind: Option<String>,
    }
);

raw_table!(
    /// `[measurement]` of kind `"laboratory"`.
    RawLabSensors [] {
        pub kind: Option<String>,
        pub position_noise_um: Option<f64>,
        pub position_resolution_um: Option<f64>,
        pub pressure_noise_bar: Option<f64>,
        pub filter_cutoff_hz: Option<f64>,
        pub velocity_filter_cutoff_hz: Option<f64>,
        /// 0 for raw pressures.
        pub pressure_filter_cutoff_hz: Option<f64>,
        /// "butterworth" or "kalman"
        pub estimator: Option<String>,
        /// kalman only [m^2/s^5]
        pub process_noise: Option<f64>,
    }
);

raw_table!(
    /// `[integrator]` of method `"rk4"`.
    RawRk4 [] {
        pub method: Option<String>,
        pub substeps: Option<i64>,
    }
);

raw_table!(
    /// `[integrator]` of method `"dopri5"`.
    RawDopri5 [] {
        pub method: Option<String>,
        pub rtol: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.reference]` of kind `"sweep"`.
    RawSweep [] {
        pub kind: Option<String>,
        pub centre: Option<f64>,
        pub amplitude: Option<f64>,
        pub period: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.reference]` of kind `"step"`.
    RawStepReference [] {
        pub kind: Option<String>,
        /// [m]
        pub initial: Option<f64>,
        /// [m]
        #[serde(rename = "final")]
        pub final_value: Option<f64>,
        /// [s]
        pub time: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.reference]` of kind `"smooth-step"`.
    RawSmoothStepReference [] {
        pub kind: Option<String>,
        /// [m]
        pub initial: Option<f64>,
        /// [m]
        #[serde(rename = "final")]
        pub final_value: Option<f64>,
        /// [s]
        pub time: Option<f64>,
        /// [s]
        pub rise_time: Option<f64>,
    }
);

raw_table!(
    /// `[hssN.reference]` of kind `"none"`.
    RawNoReference [] {
        pub kind: Option<String>,
    }
);

raw_table!(
    /// `[metrics]`.
    RawMetrics [] {
        pub windows: Option<Vec<RawWindow>>,
    }
);

raw_table!(
    /// `[[metrics.windows]]`.
    RawWindow [] {
        pub name: Option<String>,
        pub start: Option<f64>,
        pub end: Option<f64>,
    }
);

/// A resolved kind table as the plain table the raw scenario holds.
pub fn to_table<T: Serialize>(raw: &T) -> toml::Table {
    toml::Table::try_from(raw).expect("a table of plain numbers, strings and tables serialises")
}

/// Writes the resolved scenario as TOML.
pub fn to_toml(raw: &RawScenario) -> String {
    let body = toml::to_string(raw).expect("a scenario of plain numbers, strings and tables serialises");
    format!("# Resolved hydroservo scenario: every default written out.\n{body}")
}
