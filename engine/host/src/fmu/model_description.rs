//! What forcelab reads of an FMU's `modelDescription.xml`: the header, `<CoSimulation>` and
//! the `<ModelVariables>` (name, value reference, causality, type, start, min, max, unit).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// A variable's causality (FMI 3.0 §2.4.7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// `parameter`: set by the importer before initialisation.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `structuralParameter`.
    StructuralParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local` (the default).
    Local,
    /// `independent` (time).
    Independent,
}

impl Causality {
    /// The attribute value as written in the XML.
    pub fn name(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::StructuralParameter => "structuralParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
            Self::Independent => "independent",
        }
    }

    fn parse(text: &str) -> Option<Self> {
        [
            Self::Parameter,
            Self::CalculatedParameter,
            Self::StructuralParameter,
            Self::Input,
            Self::Output,
            Self::Local,
            Self::Independent,
        ]
        .into_iter()
        .find(|c| c.name() == text)
    }
}

/// One model variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its unique name.
    pub name: String,
    /// Its value reference.
    pub value_reference: u32,
    /// Its causality.
    pub causality: Causality,
    /// Its element name: `Float64`, `Int32`, `Boolean`...
    pub type_name: String,
    /// Whether it has `<Dimension>` children (an array).
    pub is_array: bool,
    /// `start`, for a scalar Float64 that has one.
    pub start: Option<f64>,
    /// `min`, for a Float64 that has one.
    pub min: Option<f64>,
    /// `max`, for a Float64 that has one.
    pub max: Option<f64>,
    /// `unit`, if declared.
    pub unit: Option<String>,
}

impl Variable {
    /// Whether forcelab can map it: a scalar Float64.
    pub fn is_scalar_float64(&self) -> bool {
        self.type_name == "Float64" && !self.is_array
    }
}

/// The parts of `modelDescription.xml` forcelab uses.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` (forcelab requires `3.0`).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `version` of the model, empty if absent.
    pub version: String,
    /// `instantiationToken`.
    pub instantiation_token: String,
    /// `modelIdentifier` of `<CoSimulation>` (the binary's file name without extension).
    pub model_identifier: String,
    /// Every variable, in document order.
    pub variables: Vec<Variable>,
}

/// Why a `modelDescription.xml` was refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DescriptionError {
    /// 1-based line of the offending element, where one applies.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl ModelDescription {
    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Parses and checks the document: FMI 3.0, with `<CoSimulation>`, every variable with a
    /// name and a value reference, no name twice.
    pub fn parse(xml: &str) -> Result<Self, DescriptionError> {
        let mut parser = Parser::new(xml);
        parser.run()?;
        parser.finish()
    }
}

/// The state of the one pass over the document.
struct Parser<'x> {
    xml: &'x str,
    reader: Reader<&'x [u8]>,
    root: Option<(usize, Header)>,
    model_identifier: Option<String>,
    variables: Vec<Variable>,
    /// Depth of the open elements, and of `<ModelVariables>` while inside it.
    depth: usize,
    variables_depth: Option<usize>,
}

/// The root element's attributes.
#[derive(Default)]
struct Header {
    fmi_version: Option<String>,
    model_name: Option<String>,
    version: Option<String>,
    instantiation_token: Option<String>,
}

impl<'x> Parser<'x> {
    fn new(xml: &'x str) -> Self {
        Self {
            xml,
            reader: Reader::from_str(xml),
            root: None,
            model_identifier: None,
            variables: Vec::new(),
            depth: 0,
            variables_depth: None,
        }
    }

    fn line(&self, offset: u64) -> usize {
        let end = usize::try_from(offset)
            .unwrap_or(usize::MAX)
            .min(self.xml.len());
        self.xml.as_bytes()[..end]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1
    }

    fn error(&self, offset: u64, message: impl Into<String>) -> DescriptionError {
        DescriptionError {
            line: Some(self.line(offset)),
            message: message.into(),
        }
    }

    fn run(&mut self) -> Result<(), DescriptionError> {
        loop {
            let offset = self.reader.buffer_position();
            let event = self.reader.read_event().map_err(|e| {
                self.error(
                    self.reader.error_position(),
                    format!("not well-formed XML: {e}"),
                )
            })?;
            match event {
                Event::Start(e) => {
                    self.element(&e, offset)?;
                    self.depth += 1;
                }
                Event::Empty(e) => self.element(&e, offset)?,
                Event::End(_) => {
                    self.depth = self.depth.saturating_sub(1);
                    if self.variables_depth == Some(self.depth) {
                        self.variables_depth = None;
                    }
                }
                Event::Eof => return Ok(()),
                _ => {}
            }
        }
    }

    /// One opening (or empty) element at `offset`, at the current depth.
    fn element(&mut self, e: &BytesStart<'_>, offset: u64) -> Result<(), DescriptionError> {
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let attrs = self.attributes(e, offset)?;
        let get = |key: &str| attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        match (self.depth, self.variables_depth) {
            (0, _) => {
                if name != "fmiModelDescription" {
                    return Err(self.error(
                        offset,
                        format!("the root element is <{name}>, not <fmiModelDescription>"),
                    ));
                }
                let header = Header {
                    fmi_version: get("fmiVersion"),
                    model_name: get("modelName"),
                    version: get("version"),
                    instantiation_token: get("instantiationToken"),
                };
                self.root = Some((usize::try_from(offset).unwrap_or(0), header));
            }
            (1, _) if name == "CoSimulation" => {
                self.model_identifier =
                    Some(get("modelIdentifier").ok_or_else(|| {
                        self.error(offset, "<CoSimulation> has no modelIdentifier")
                    })?);
            }
            (1, _) if name == "ModelVariables" => self.variables_depth = Some(1),
            (d, Some(v)) if d == v + 1 => {
                let variable = self.variable(&name, &get, offset)?;
                self.variables.push(variable);
            }
            (d, Some(v)) if d == v + 2 && name == "Dimension" => {
                if let Some(last) = self.variables.last_mut() {
                    last.is_array = true;
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn attributes(
        &self,
        e: &BytesStart<'_>,
        offset: u64,
    ) -> Result<Vec<(String, String)>, DescriptionError> {
        e.attributes()
            .map(|a| {
                let a = a.map_err(|err| self.error(offset, format!("bad attribute: {err}")))?;
                let value = a
                    .decode_and_unescape_value(self.reader.decoder())
                    .map_err(|err| self.error(offset, format!("bad attribute value: {err}")))?;
                Ok((
                    String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                    value.into_owned(),
                ))
            })
            .collect()
    }

    fn variable(
        &self,
        type_name: &str,
        get: &dyn Fn(&str) -> Option<String>,
        offset: u64,
    ) -> Result<Variable, DescriptionError> {
        let name = get("name")
            .filter(|n| !n.is_empty())
            .ok_or_else(|| self.error(offset, format!("a <{type_name}> variable has no name")))?;
        let at = |what: String| self.error(offset, format!("variable `{name}`: {what}"));
        let value_reference = get("valueReference")
            .ok_or_else(|| at("no valueReference".into()))?
            .trim()
            .parse::<u32>()
            .map_err(|_| at("valueReference is not an unsigned 32-bit integer".into()))?;
        let causality = match get("causality") {
            None => Causality::Local,
            Some(c) => {
                Causality::parse(&c).ok_or_else(|| at(format!("unknown causality `{c}`")))?
            }
        };
        let float = type_name == "Float64";
        let number = |key: &str| -> Result<Option<f64>, DescriptionError> {
            match get(key) {
                Some(text) if float => text
                    .trim()
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| at(format!("{key} `{text}` is not a number"))),
                _ => Ok(None),
            }
        };
        Ok(Variable {
            value_reference,
            causality,
            type_name: type_name.to_string(),
            is_array: false,
            // A start of an array holds several numbers: only a scalar's is kept.
            start: number("start").unwrap_or(None),
            min: number("min")?,
            max: number("max")?,
            unit: get("unit"),
            name,
        })
    }

    fn finish(mut self) -> Result<ModelDescription, DescriptionError> {
        let Some((offset, header)) = self.root.take() else {
            return Err(DescriptionError {
                line: None,
                message: "no <fmiModelDescription> element".into(),
            });
        };
        let offset = offset as u64;
        let version = header.fmi_version.unwrap_or_default();
        if version != "3.0" && !version.starts_with("3.0.") {
            return Err(self.error(
                offset,
                format!("fmiVersion is `{version}`: forcelab runs FMI 3.0 FMUs"),
            ));
        }
        let model_identifier = self.model_identifier.clone().ok_or_else(|| {
            self.error(offset, "no <CoSimulation> element: forcelab runs co-simulation FMUs only (not model exchange or scheduled execution)")
        })?;
        let instantiation_token = header
            .instantiation_token
            .ok_or_else(|| self.error(offset, "<fmiModelDescription> has no instantiationToken"))?;
        let mut seen = std::collections::BTreeSet::new();
        if let Some(twice) = self
            .variables
            .iter()
            .find(|v| !seen.insert(v.name.as_str()))
        {
            return Err(DescriptionError {
                line: None,
                message: format!("variable name `{}` is declared twice", twice.name),
            });
        }
        Ok(ModelDescription {
            fmi_version: version,
            model_name: header
                .model_name
                .unwrap_or_else(|| model_identifier.clone()),
            version: header.version.unwrap_or_default(),
            instantiation_token,
            model_identifier,
            variables: std::mem::take(&mut self.variables),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="pi_force" version="1.2"
    instantiationToken="{8c4e810f-3df3-4a00-8276-176fa3c9f000}">
  <CoSimulation modelIdentifier="pi_force" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="N"/></UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="kfp" valueReference="1" causality="parameter" variability="fixed" start="0.5" min="0" max="10"/>
    <Float64 name="fy" valueReference="2" causality="input" start="0" unit="N"/>
    <Float64 name="tau_beam_joint" valueReference="3" causality="output"/>
    <Float64 name="gains" valueReference="4" causality="parameter" variability="fixed" start="1 2">
      <Dimension start="2"/>
    </Float64>
    <Int32 name="mode" valueReference="5" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="state" valueReference="6"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="3"/></ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn reads_the_header_and_the_variables() {
        let md = ModelDescription::parse(GOOD).unwrap();
        assert_eq!(md.model_name, "pi_force");
        assert_eq!(md.version, "1.2");
        assert_eq!(md.model_identifier, "pi_force");
        assert_eq!(
            md.instantiation_token,
            "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
        );
        assert_eq!(md.variables.len(), 7);
        let kfp = md.variable("kfp").unwrap();
        assert_eq!(kfp.causality, Causality::Parameter);
        assert_eq!(
            (kfp.value_reference, kfp.start, kfp.min, kfp.max),
            (1, Some(0.5), Some(0.0), Some(10.0))
        );
        assert!(kfp.is_scalar_float64());
        let fy = md.variable("fy").unwrap();
        assert_eq!(
            (fy.causality, fy.unit.as_deref()),
            (Causality::Input, Some("N"))
        );
        assert!(md.variable("gains").unwrap().is_array);
        assert!(!md.variable("gains").unwrap().is_scalar_float64());
        assert_eq!(md.variable("mode").unwrap().type_name, "Int32");
        assert!(!md.variable("mode").unwrap().is_scalar_float64());
        assert_eq!(md.variable("state").unwrap().causality, Causality::Local);
        assert!(md.variable("ModelStructure").is_none());
    }

    fn refused(xml: &str) -> DescriptionError {
        ModelDescription::parse(xml).unwrap_err()
    }

    #[test]
    fn refuses_other_versions_and_kinds() {
        let fmi2 = GOOD.replace(r#"fmiVersion="3.0""#, r#"fmiVersion="2.0""#);
        let e = refused(&fmi2);
        assert!(e.message.contains("fmiVersion is `2.0`"), "{e:?}");
        assert_eq!(e.line, Some(2));
        let me = GOOD.replace("<CoSimulation", "<ModelExchange");
        assert!(refused(&me).message.contains("no <CoSimulation> element"));
        let no_token = GOOD.replace("instantiationToken=", "token=");
        assert!(refused(&no_token).message.contains("no instantiationToken"));
    }

    #[test]
    fn refuses_bad_variables_with_their_line() {
        let twice = GOOD.replace(r#"name="state""#, r#"name="kfp""#);
        assert!(refused(&twice).message.contains("`kfp` is declared twice"));
        let vr = GOOD.replace(r#"valueReference="2""#, r#"valueReference="-2""#);
        let e = refused(&vr);
        assert_eq!(e.line, Some(9));
        assert!(e.message.contains("variable `fy`: valueReference"), "{e:?}");
        let causality = GOOD.replace(r#"causality="output""#, r#"causality="outptu""#);
        let e = refused(&causality);
        assert!(e.message.contains("unknown causality `outptu`"), "{e:?}");
        let min = GOOD.replace(r#"min="0""#, r#"min="zero""#);
        assert!(refused(&min).message.contains("min `zero` is not a number"));
        let broken = GOOD.replace("</ModelVariables>", "</ModelVariable>");
        let e = refused(&broken);
        assert!(e.message.contains("not well-formed XML"), "{e:?}");
        assert!(e.line.is_some());
        assert!(refused("").message.contains("no <fmiModelDescription>"));
    }
}
