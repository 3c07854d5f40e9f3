//! `modelDescription.xml` for FMI 2.0 and 3.0 co-simulation: flat variable
//! names, units in SI base units (`UnitDefinitions`), the scenario's keys
//! as fixed parameters with their start values, the internal step as the
//! default experiment's step (and FMI 3's `fixedInternalStepSize`), and a
//! GUID that is a hash of everything the FMU holds but the date.

use std::fmt::Write;

use sha2::{Digest, Sha256};

use hydroservo_study::fmu::units::{BASE_UNITS, base_unit};
use hydroservo_study::fmu::{Causality, Model, VarType, Variable};

/// The FMI version an FMU is exported for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Two,
    /// FMI 3.0.
    Three,
}

impl FmiVersion {
    /// The version called `n` (`2` or `3`); the error names the key, the
    /// value and the allowed values.
    pub fn parse(n: &str) -> Result<FmiVersion, String> {
        match n.trim() {
            "2" | "2.0" => Ok(FmiVersion::Two),
            "3" | "3.0" => Ok(FmiVersion::Three),
            _ => Err(format!("fmi = {n:?} is not an FMI version: allowed are 2 and 3")),
        }
    }
}

/// What a description says beside the model's variables.
#[derive(Debug, Clone)]
pub struct Header<'a> {
    /// `modelIdentifier`: the binary's file stem, a C identifier.
    pub model_identifier: &'a str,
    /// `generationTool`.
    pub tool: &'a str,
    /// `generationDateAndTime`, `YYYY-MM-DDThh:mm:ssZ`.
    pub date: &'a str,
}

/// The value reference of FMI 3's independent variable `time`: after the
/// model's variables.
pub fn time_reference(model: &Model) -> usize {
    model.variables().len()
}

fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c if (c as u32) < 0x20 => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A number as XML's `xs:double` reads it back exactly.
fn number(v: f64) -> String {
    format!("{v:?}")
}

/// The units the variables use that this crate can write in SI base units,
/// each once, and the `UnitDefinitions` element.
fn unit_definitions(model: &Model) -> (Vec<String>, String) {
    let mut names: Vec<String> = Vec::new();
    for v in model.variables() {
        if base_unit(&v.unit).is_some() && !names.contains(&v.unit) {
            names.push(v.unit.clone());
        }
    }
    let mut xml = String::from("  <UnitDefinitions>\n");
    for name in &names {
        let Some(b) = base_unit(name) else { continue };
        let mut attrs = String::new();
        for (symbol, e) in BASE_UNITS.iter().zip(b.exponents) {
            if e != 0 {
                let _ = write!(attrs, " {symbol}=\"{e}\"");
            }
        }
        if b.factor != 1.0 {
            let _ = write!(attrs, " factor=\"{}\"", number(b.factor));
        }
        let _ = writeln!(xml, "    <Unit name=\"{}\">\n      <BaseUnit{attrs}/>\n    </Unit>", escape(name));
    }
    xml.push_str("  </UnitDefinitions>\n");
    (names, xml)
}

fn attrs_of(v: &Variable) -> String {
    let mut a = String::new();
    if !v.description.is_empty() {
        let _ = write!(a, " description=\"{}\"", escape(&v.description));
    }
    let (causality, variability) = match v.causality {
        Causality::Parameter => ("parameter", "fixed"),
        Causality::Input => ("input", "continuous"),
        Causality::Output => ("output", "continuous"),
    };
    let _ = write!(a, " causality=\"{causality}\" variability=\"{variability}\"");
    if v.causality == Causality::Parameter {
        a.push_str(" initial=\"exact\"");
    }
    a
}

fn start_of(v: &Variable) -> Option<String> {
    match v.causality {
        Causality::Output => None,
        _ => Some(match v.kind {
            VarType::Real => number(v.start),
            VarType::Integer => format!("{}", v.start as i64),
            VarType::Boolean => (if v.start != 0.0 { "true" } else { "false" }).into(),
        }),
    }
}

fn unit_attr(v: &Variable, units: &[String]) -> String {
    if units.contains(&v.unit) { format!(" unit=\"{}\"", escape(&v.unit)) } else { String::new() }
}

fn default_experiment(model: &Model) -> String {
    let s = model.scenario();
    format!(
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
        number(s.config.duration),
        number(model.sample_period())
    )
}

/// The description of `model` for `version`, with `guid` (FMI 3: the
/// instantiation token).
pub fn model_description(model: &Model, version: FmiVersion, header: &Header<'_>, guid: &str) -> String {
    match version {
        FmiVersion::Two => fmi2(model, header, guid),
        FmiVersion::Three => fmi3(model, header, guid),
    }
}

fn model_attrs(model: &Model, header: &Header<'_>) -> String {
    let s = model.scenario();
    format!(
        " modelName=\"{}\" description=\"{} ({} part)\" generationTool=\"{}\" generationDateAndTime=\"{}\" \
         variableNamingConvention=\"flat\"",
        escape(&s.name),
        escape(&s.description),
        model.part(),
        escape(header.tool),
        escape(header.date)
    )
}

fn fmi2(model: &Model, header: &Header<'_>, guid: &str) -> String {
    let (units, unit_xml) = unit_definitions(model);
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" guid=\"{guid}\"{} numberOfEventIndicators=\"0\">",
        model_attrs(model, header)
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"{}\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>",
        header.model_identifier,
        model.can_roll_back()
    );
    x.push_str(&unit_xml);
    x.push_str(&default_experiment(model));
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in model.variables().iter().enumerate() {
        let element = match v.kind {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        };
        let start = start_of(v).map_or(String::new(), |s| format!(" start=\"{s}\""));
        let unit = if v.kind == VarType::Real { unit_attr(v, &units) } else { String::new() };
        let _ = writeln!(
            x,
            "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\"{}>\n      <{element}{start}{unit}/>\n    </ScalarVariable>",
            escape(&v.name),
            attrs_of(v)
        );
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = model
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn fmi3(model: &Model, header: &Header<'_>, token: &str) -> String {
    let (units, unit_xml) = unit_definitions(model);
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"3.0\" instantiationToken=\"{token}\"{}>",
        model_attrs(model, header)
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"{}\" canSerializeFMUState=\"false\" \
         providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" \
         canHandleVariableCommunicationStepSize=\"true\" fixedInternalStepSize=\"{}\" maxOutputDerivativeOrder=\"0\" \
         providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\" \
         canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\" \
         providesEvaluateDiscreteStates=\"false\"/>",
        header.model_identifier,
        model.can_roll_back(),
        number(model.sample_period())
    );
    x.push_str(&unit_xml);
    x.push_str(&default_experiment(model));
    x.push_str("  <ModelVariables>\n");
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{}\" causality=\"independent\" variability=\"continuous\" \
         description=\"Simulation time\" unit=\"s\"/>",
        time_reference(model)
    );
    for (vr, v) in model.variables().iter().enumerate() {
        let element = match v.kind {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
        };
        let start = start_of(v).map_or(String::new(), |s| format!(" start=\"{s}\""));
        let unit = if v.kind == VarType::Real { unit_attr(v, &units) } else { String::new() };
        let _ = writeln!(
            x,
            "    <{element} name=\"{}\" valueReference=\"{vr}\"{}{start}{unit}/>",
            escape(&v.name),
            attrs_of(v)
        );
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<usize> = model
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, "    <Output valueReference=\"{i}\"/>");
    }
    for i in &outputs {
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{i}\"/>");
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// The GUID of an FMU: SHA-256 of `parts` (the description written with
/// a placeholder GUID and without its date, the resources, the binary),
/// as `{8-4-4-4-12}` hex digits.
pub fn guid(parts: &[&[u8]]) -> String {
    let mut h = Sha256::new();
    for p in parts {
        h.update((p.len() as u64).to_le_bytes());
        h.update(p);
    }
    let d = h.finalize();
    let hex: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}
