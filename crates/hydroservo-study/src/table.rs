//! The trajectory as named columns of equal length, each with what it
//! holds: the one place where column names are made, so that the CSV
//! writer, the figures and the claims agree on them.

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Sample time `t` \[s\].
    Time,
    /// True piston position `x` \[m\].
    Position,
    /// True piston velocity `v` \[m/s\].
    Velocity,
    /// Chamber A pressure `pA` \[Pa\].
    PressureA,
    /// Chamber B pressure `pB` \[Pa\].
    PressureB,
    /// Valve command `u`, held until the next sample.
    Command,
    /// Reference position `x_ref` \[m\].
    Reference,
    /// Tracking error of the true position `e = x - x_ref` \[m\].
    Error,
    /// The reference's velocity `v_ref` \[m/s\], as the controller got it.
    ReferenceVelocity,
    /// The reference's acceleration `a_ref` \[m/s^2\].
    ReferenceAcceleration,
    /// The reference's jerk `j_ref` \[m/s^3\].
    ReferenceJerk,
    /// Spool position seen by the flow law `spool`.
    Spool,
    /// Piston acceleration `a` \[m/s^2\].
    Acceleration,
    /// Measured position `x_meas` \[m\].
    MeasuredPosition,
    /// Measured velocity `v_meas` \[m/s\].
    MeasuredVelocity,
    /// Measured chamber A pressure `pA_meas` \[Pa\].
    MeasuredPressureA,
    /// Measured chamber B pressure `pB_meas` \[Pa\].
    MeasuredPressureB,
    /// Estimated position `x_est` \[m\] (Kalman estimator).
    EstimatedPosition,
    /// Estimated velocity `v_est` \[m/s\].
    EstimatedVelocity,
    /// Estimated acceleration `a_est` \[m/s^2\].
    EstimatedAcceleration,
    /// Supply pressure `pS` \[Pa\], on a supply with a state of its own.
    SupplyPressure,
    /// Measured supply pressure `pS_meas` \[Pa\].
    MeasuredSupplyPressure,
    /// Gas volume in chamber A below the cavitation floor, the oil it
    /// lacks, `cavA` \[m^3\].
    DeficitA,
    /// Gas volume in chamber B below the cavitation floor `cavB` \[m^3\].
    DeficitB,
    /// A controller's channel, by its name.
    Channel(&'static str),
}

impl Quantity {
    /// The column name for axis `axis` (0-based); `t` ignores it. A channel
    /// whose name ends in a digit gets an underscore before the axis number
    /// (`a1` of HSS 2 is `a1_2`), others none (`nu2`).
    pub fn column(self, axis: usize) -> String {
        let n = axis + 1;
        match self {
            Quantity::Time => "t".into(),
            Quantity::Position => format!("x{n}"),
            Quantity::Velocity => format!("v{n}"),
            Quantity::PressureA => format!("pA{n}"),
            Quantity::PressureB => format!("pB{n}"),
            Quantity::Command => format!("u{n}"),
            Quantity::Reference => format!("x{n}_ref"),
            Quantity::Error => format!("e{n}"),
            Quantity::ReferenceVelocity => format!("v{n}_ref"),
            Quantity::ReferenceAcceleration => format!("a{n}_ref"),
            Quantity::ReferenceJerk => format!("j{n}_ref"),
            Quantity::Spool => format!("spool{n}"),
            Quantity::Acceleration => format!("a{n}"),
            Quantity::MeasuredPosition => format!("x{n}_meas"),
            Quantity::MeasuredVelocity => format!("v{n}_meas"),
            Quantity::MeasuredPressureA => format!("pA{n}_meas"),
            Quantity::MeasuredPressureB => format!("pB{n}_meas"),
            Quantity::EstimatedPosition => format!("x{n}_est"),
            Quantity::EstimatedVelocity => format!("v{n}_est"),
            Quantity::EstimatedAcceleration => format!("a{n}_est"),
            Quantity::SupplyPressure => "pS".into(),
            Quantity::MeasuredSupplyPressure => "pS_meas".into(),
            Quantity::DeficitA => format!("cavA{n}"),
            Quantity::DeficitB => format!("cavB{n}"),
            Quantity::Channel(name) if name.ends_with(|c: char| c.is_ascii_digit()) => format!("{name}_{n}"),
            Quantity::Channel(name) => format!("{name}{n}"),
        }
    }
}

/// One column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its name in `trajectory.csv`.
    pub name: String,
    /// What it holds.
    pub quantity: Quantity,
    /// The axis it belongs to (`None` for `t`).
    pub axis: Option<usize>,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// Named columns of equal length: the trajectory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// In output order.
    pub columns: Vec<Column>,
}

impl Table {
    /// Appends a column of `quantity` for `axis`.
    pub fn push(&mut self, quantity: Quantity, axis: Option<usize>, values: Vec<f64>) {
        let name = quantity.column(axis.unwrap_or(0));
        self.columns.push(Column { name, quantity, axis, values });
    }

    /// The column called `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }

    /// The column of `quantity` for `axis`.
    pub fn axis(&self, quantity: Quantity, axis: usize) -> Option<&[f64]> {
        self.columns.iter().find(|c| c.quantity == quantity && c.axis == Some(axis)).map(|c| c.values.as_slice())
    }

    /// The sample times.
    pub fn time(&self) -> &[f64] {
        self.columns.iter().find(|c| c.quantity == Quantity::Time).map_or(&[], |c| c.values.as_slice())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_names() {
        assert_eq!(Quantity::Error.column(0), "e1");
        assert_eq!(Quantity::MeasuredPressureB.column(1), "pB2_meas");
        assert_eq!(Quantity::Channel("nu").column(1), "nu2");
        assert_eq!(Quantity::Channel("a3").column(0), "a3_1");
    }
}
