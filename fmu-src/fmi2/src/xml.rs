//! Renders `modelDescription.xml` from an [`Interface`] with serde + quick-xml.
//!
//! ModelStructure is computed by the rules of FMI 2.0 §2.2.8: `<Outputs>` lists every
//! causality=output variable; `<InitialUnknowns>` lists exactly the outputs with
//! initial=approx|calculated and every calculatedParameter, sorted by index (no continuous
//! states in a CS-only FMU). Indices are 1-based positions in `<ModelVariables>`.

use crate::variables::{
    BaseType, Causality, Initial, Interface, KNOWN_UNITS, LOG_CATEGORIES, Start,
};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Fmd<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'a str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'a str,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSim<'a>,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    units: Option<Units>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    types: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: Categories,
    #[serde(rename = "DefaultExperiment", skip_serializing_if = "Option::is_none")]
    default_experiment: Option<Experiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSim<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    only_once: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct Units {
    #[serde(rename = "Unit")]
    unit: Vec<Unit>,
}
#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base: BaseUnitXml,
}
#[derive(Serialize)]
struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<String>,
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    offset: Option<String>,
}
fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType")]
    simple_type: Vec<SimpleType>,
}
#[derive(Serialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationXml,
}
#[derive(Serialize)]
struct EnumerationXml {
    #[serde(rename = "Item")]
    item: Vec<Item>,
}
#[derive(Serialize)]
struct Item {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    description: String,
}

#[derive(Serialize)]
struct Categories {
    #[serde(rename = "Category")]
    category: Vec<Category>,
}
#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct Experiment {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}
#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: TypeElem,
}
#[derive(Serialize)]
enum TypeElem {
    Real(RealAttrs),
    Integer(OtherAttrs),
    Boolean(OtherAttrs),
    String(OtherAttrs),
    Enumeration(EnumAttrs),
}
#[derive(Serialize)]
struct EnumAttrs {
    #[serde(rename = "@declaredType")]
    declared_type: String,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}
#[derive(Serialize)]
struct RealAttrs {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}
#[derive(Serialize)]
struct OtherAttrs {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<UnknownList>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<UnknownList>,
}
#[derive(Serialize)]
struct UnknownList {
    #[serde(rename = "Unknown")]
    unknown: Vec<Unknown>,
}
#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

/// Format a Real for XML: shortest round-trip text, `xs:double` syntax.
pub fn fmt_real(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "INF".into() } else { "-INF".into() }
    } else {
        format!("{x:?}")
    }
}

/// One `<Unknown>`: 1-based index and dependencies as 1-based indices (`None`: all knowns).
pub type UnknownEntry = (usize, Option<Vec<usize>>);

/// The ModelStructure lists: `<Outputs>` entries and the `<InitialUnknowns>` indices.
pub fn model_structure(i: &Interface) -> (Vec<UnknownEntry>, Vec<usize>) {
    let index_of = |vr: u32| vr as usize + 1; // vr == position in the table
    let outputs = i
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let deps = v.dependencies.as_ref().map(|d| {
                let mut d: Vec<usize> = d.iter().map(|vr| index_of(*vr)).collect();
                d.sort_unstable();
                d
            });
            (index_of(v.value_reference), deps)
        })
        .collect();
    let mut initial_unknowns: Vec<usize> = i
        .variables
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output
                && matches!(
                    v.effective_initial(),
                    Some(Initial::Approx | Initial::Calculated)
                ))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|v| index_of(v.value_reference))
        .collect();
    initial_unknowns.sort_unstable();
    (outputs, initial_unknowns)
}

/// Render `modelDescription.xml`.
pub fn render(i: &Interface) -> String {
    let mut used_units: Vec<&str> = i
        .variables
        .iter()
        .filter_map(|v| v.unit.as_deref())
        .collect();
    used_units.sort_unstable();
    used_units.dedup();
    let units = (!used_units.is_empty()).then(|| Units {
        unit: KNOWN_UNITS
            .iter()
            .filter(|(n, _)| used_units.contains(n))
            .map(|(n, u)| Unit {
                name: (*n).to_owned(),
                base: BaseUnitXml {
                    kg: u.exponents[0],
                    m: u.exponents[1],
                    s: u.exponents[2],
                    a: u.exponents[3],
                    k: u.exponents[4],
                    mol: u.exponents[5],
                    cd: u.exponents[6],
                    rad: u.exponents[7],
                    factor: (u.factor != 1.0).then(|| fmt_real(u.factor)),
                    offset: (u.offset != 0.0).then(|| fmt_real(u.offset)),
                },
            })
            .collect(),
    });
    let variables = i
        .variables
        .iter()
        .map(|v| {
            let ty = match &v.start {
                Start::Real(s) => TypeElem::Real(RealAttrs {
                    unit: v.unit.clone(),
                    min: v.min.map(fmt_real),
                    max: v.max.map(fmt_real),
                    start: s.map(fmt_real),
                }),
                Start::Integer(s) => match &v.enumeration {
                    Some(e) => TypeElem::Enumeration(EnumAttrs {
                        declared_type: e.name.clone(),
                        start: s.map(|x| x.to_string()),
                    }),
                    None => TypeElem::Integer(OtherAttrs {
                        start: s.map(|x| x.to_string()),
                    }),
                },
                Start::Boolean(s) => TypeElem::Boolean(OtherAttrs {
                    start: s.map(|x| x.to_string()),
                }),
                Start::String(s) => TypeElem::String(OtherAttrs { start: s.clone() }),
            };
            debug_assert_eq!(
                v.start.base_type() == BaseType::Real,
                matches!(ty, TypeElem::Real(_))
            );
            ScalarVariable {
                name: v.name.clone(),
                value_reference: v.value_reference,
                description: (!v.description.is_empty()).then(|| v.description.clone()),
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                initial: v.initial.map(Initial::as_str),
                ty,
            }
        })
        .collect();
    let (outputs, initial_unknowns) = model_structure(i);
    let join = |d: &[usize]| {
        d.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let outputs = (!outputs.is_empty()).then(|| UnknownList {
        unknown: outputs
            .iter()
            .map(|(index, deps)| Unknown {
                index: *index,
                dependencies: deps.as_ref().map(|d| join(d)),
                dependencies_kind: deps
                    .as_ref()
                    .map(|d| d.iter().map(|_| "dependent").collect::<Vec<_>>().join(" ")),
            })
            .collect(),
    });
    let initial_unknowns = (!initial_unknowns.is_empty()).then(|| UnknownList {
        unknown: initial_unknowns
            .iter()
            .map(|index| Unknown {
                index: *index,
                dependencies: None,
                dependencies_kind: None,
            })
            .collect(),
    });
    let fmd = Fmd {
        fmi_version: "2.0",
        model_name: &i.model_identifier,
        guid: i.guid(),
        description: &i.description,
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: "qddot fmi2 export layer",
        naming: "structured",
        co_simulation: CoSim {
            model_identifier: &i.model_identifier,
            variable_step: true,
            interpolate: false,
            max_output_derivative_order: 0,
            only_once: false,
            no_memory_management: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: false,
        },
        units,
        types: {
            let types = i.enumeration_types();
            (!types.is_empty()).then(|| TypeDefinitions {
                simple_type: types
                    .into_iter()
                    .map(|e| SimpleType {
                        name: e.name.clone(),
                        description: e.description.clone(),
                        enumeration: EnumerationXml {
                            item: e
                                .items
                                .iter()
                                .enumerate()
                                .map(|(k, (n, d))| Item {
                                    name: n.clone(),
                                    value: k as i32 + 1,
                                    description: d.clone(),
                                })
                                .collect(),
                        },
                    })
                    .collect(),
            })
        },
        log_categories: Categories {
            category: LOG_CATEGORIES
                .iter()
                .map(|c| Category {
                    name: c.name,
                    description: c.description,
                })
                .collect(),
        },
        default_experiment: i.default_experiment.map(|d| Experiment {
            start_time: fmt_real(d.start_time),
            stop_time: fmt_real(d.stop_time),
            step_size: fmt_real(d.step_size),
        }),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs,
            initial_unknowns,
        },
    };
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    // The structs above serialise infallibly (no maps with non-string keys, no raw values).
    if let Err(e) = fmd.serialize(ser) {
        panic!("modelDescription serialisation failed: {e}");
    }
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{InterfaceBuilder, Var};

    fn interface() -> Interface {
        let mut b = InterfaceBuilder::new("Small", "a <small> & \"quoted\" model");
        let u = b.reals(2, |i| Var::real_input(format!("u[{i}]"), 0.0).unit("rad"));
        b.real(
            Var::real_output("y")
                .unit("rad/s")
                .depends_on(vec![u.first_vr]),
        );
        b.real(Var::real_parameter("k", 1e-5).description("gain"));
        b.real(Var::real_calculated_parameter("k2"));
        b.integer(Var::integer_parameter("seed", 3));
        b.boolean(Var::boolean_output("ok"));
        b.string(Var::string_parameter("mode", "ekf"));
        b.default_experiment(0.0, 20.0, 1e-3);
        b.build()
    }

    #[test]
    fn enumerations_are_declared_types_with_items() {
        let kind = crate::variables::EnumType::new(
            "Estimator",
            "which estimator",
            &[("ekf", "the EKF chain"), ("kf", "encoder only")],
        );
        let mut b = InterfaceBuilder::new("E", "d");
        b.integer(Var::enumeration_parameter("estimator", &kind, "kf"));
        b.integer(Var::enumeration_parameter("other", &kind, "ekf"));
        b.real(Var::real_output("y"));
        let i = b.build();
        assert_eq!(i.enumeration_types().len(), 1, "one type, declared once");
        let x = render(&i);
        let pos = |s: &str| x.find(s).unwrap_or_else(|| panic!("{s} missing in\n{x}"));
        assert!(pos("<CoSimulation") < pos("<TypeDefinitions"));
        assert!(pos("<TypeDefinitions") < pos("<LogCategories"));
        for line in [
            r#"<SimpleType name="Estimator" description="which estimator">"#,
            r#"<Item name="ekf" value="1" description="the EKF chain"/>"#,
            r#"<Item name="kf" value="2" description="encoder only"/>"#,
        ] {
            assert!(x.contains(line), "{line} in\n{x}");
        }
        assert!(pos(r#"<Item name="ekf""#) < pos(r#"<Item name="kf""#));
        assert!(
            x.contains(r#"<Enumeration declaredType="Estimator" start="2"/>"#),
            "{x}"
        );
        // A table of Integers with the same starts has another GUID.
        let mut c = InterfaceBuilder::new("E", "d");
        c.integer(Var::integer_parameter("estimator", 2));
        c.integer(Var::integer_parameter("other", 1));
        c.real(Var::real_output("y"));
        assert_ne!(c.build().guid(), i.guid());
        assert_eq!(kind.item(2), Some("kf"));
        assert_eq!(kind.item(3), None);
        assert_eq!(kind.item(0), None);
        assert_eq!(kind.value_of("ekf"), Some(1));
    }

    #[test]
    fn renders_the_elements_in_schema_order() {
        let x = render(&interface());
        let pos = |s: &str| x.find(s).unwrap_or_else(|| panic!("{s} missing in\n{x}"));
        assert!(pos("<CoSimulation") < pos("<UnitDefinitions"));
        assert!(pos("<UnitDefinitions") < pos("<LogCategories"));
        assert!(pos("<LogCategories") < pos("<DefaultExperiment"));
        assert!(pos("<DefaultExperiment") < pos("<ModelVariables"));
        assert!(pos("<ModelVariables") < pos("<ModelStructure"));
        assert!(x.starts_with("<?xml"));
    }

    #[test]
    fn escapes_and_formats() {
        let x = render(&interface());
        assert!(
            x.contains("a &lt;small&gt; &amp; &quot;quoted&quot; model"),
            "{x}"
        );
        assert!(x.contains("start=\"1e-5\""), "{x}");
        assert!(x.contains("<String start=\"ekf\"/>"), "{x}");
        assert!(x.contains("<Integer start=\"3\"/>"), "{x}");
        assert!(x.contains("name=\"u[1]\""));
        // only used units are defined
        assert!(x.contains("<Unit name=\"rad\">"));
        assert!(!x.contains("<Unit name=\"kg\">"));
    }

    #[test]
    fn model_structure_follows_the_rules() {
        let i = interface();
        let (outputs, iu) = model_structure(&i);
        // outputs: y (vr 2 -> index 3, depends on u[1] -> index 1), ok (vr 6 -> index 7)
        assert_eq!(outputs, vec![(3, Some(vec![1])), (7, None)]);
        // initial unknowns: the calculated outputs and the calculated parameter k2 (index 5)
        assert_eq!(iu, vec![3, 5, 7]);
        let x = render(&i);
        assert!(
            x.contains("<Unknown index=\"3\" dependencies=\"1\" dependenciesKind=\"dependent\"/>"),
            "{x}"
        );
        assert!(x.contains("<Unknown index=\"7\"/>"));
    }

    #[test]
    fn calculated_variables_carry_no_start_and_inputs_no_initial() {
        let x = render(&interface());
        let line = x.lines().find(|l| l.contains("name=\"y\"")).unwrap();
        assert!(!line.contains("initial"), "{line}");
        let y_real = x
            .split("name=\"y\"")
            .nth(1)
            .unwrap()
            .split("</ScalarVariable>")
            .next()
            .unwrap();
        assert!(!y_real.contains("start"), "{y_real}");
        let u = x
            .split("name=\"u[1]\"")
            .nth(1)
            .unwrap()
            .split("</ScalarVariable>")
            .next()
            .unwrap();
        assert!(u.contains("start=\"0.0\""), "{u}");
    }
}
