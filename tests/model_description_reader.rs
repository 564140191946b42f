//! The project's one modelDescription reader (`cosim::model_description`, used by the harness
//! and by these tests) against an independent one, rust-fmi's `fmi-schema` 0.8, on every
//! modelDescription the project has: the three committed ones and the C test FMU's.
//!
//! Why fmi-schema is the oracle and not the reader: it is strict where FMI 2.0 allows more
//! (it refuses `xmlns:xsi` on the root, `canHandleMultipleSetPerTimeInstant` and
//! `<Annotations>` on a ScalarVariable, all legal) and keeps less than the engine needs (no
//! String start values, no Enumeration items or declared types, no Real units, and
//! `dependencies=""` "depends on nothing" reads the same as an absent attribute, "depends on
//! every known"). On what it does keep, the two readers must agree field by field.

use std::path::PathBuf;

use cosim::model_description::{BaseType, Causality, Initial, ModelDescription, Variability};
use fmi_schema::fmi2 as fs;

fn files() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut v: Vec<PathBuf> = ["FlexibleJointArm", "JointStateEstimator", "JointTrajectory"]
        .iter()
        .map(|id| root.join("modelDescription").join(format!("{id}.xml")))
        .collect();
    v.push(root.join("tests/fixtures/c-fmu/modelDescription.xml"));
    v
}

fn causality(c: &fs::Causality) -> Causality {
    match c {
        fs::Causality::Parameter => Causality::Parameter,
        fs::Causality::CalculatedParameter => Causality::CalculatedParameter,
        fs::Causality::Input => Causality::Input,
        fs::Causality::Output => Causality::Output,
        fs::Causality::Local => Causality::Local,
        fs::Causality::Independent => Causality::Independent,
    }
}

fn variability(v: Option<fs::Variability>) -> Variability {
    match v {
        Some(fs::Variability::Constant) => Variability::Constant,
        Some(fs::Variability::Fixed) => Variability::Fixed,
        Some(fs::Variability::Tunable) => Variability::Tunable,
        Some(fs::Variability::Discrete) => Variability::Discrete,
        Some(fs::Variability::Continuous) | None => Variability::Continuous,
    }
}

fn initial(i: &Option<fs::Initial>) -> Option<Initial> {
    i.as_ref().map(|i| match i {
        fs::Initial::Exact => Initial::Exact,
        fs::Initial::Approx => Initial::Approx,
        fs::Initial::Calculated => Initial::Calculated,
    })
}

#[test]
fn both_readers_agree_on_every_modeldescription_of_the_project() {
    for path in files() {
        let xml = std::fs::read_to_string(&path).expect("read the modelDescription");
        let ours = ModelDescription::parse(&xml).expect("cosim reads it");
        let theirs: fs::Fmi2ModelDescription = xml
            .parse()
            .unwrap_or_else(|e| panic!("fmi-schema refuses {}: {e:?}", path.display()));
        let at = path.display();
        assert_eq!(ours.fmi_version, theirs.fmi_version, "{at}");
        assert_eq!(ours.model_name, theirs.model_name, "{at}");
        assert_eq!(ours.guid, theirs.guid, "{at}");
        assert_eq!(ours.description, theirs.description, "{at}");
        assert_eq!(ours.generation_tool, theirs.generation_tool, "{at}");
        let cs = theirs.co_simulation.as_ref().expect("CoSimulation");
        let our_cs = ours.co_simulation.as_ref().expect("CoSimulation");
        assert_eq!(our_cs.model_identifier, cs.model_identifier, "{at}");
        assert_eq!(
            our_cs.can_handle_variable_communication_step_size,
            cs.can_handle_variable_communication_step_size
                .unwrap_or(false),
            "{at}"
        );
        assert_eq!(
            our_cs.can_get_and_set_fmu_state,
            cs.can_get_and_set_fmu_state.unwrap_or(false),
            "{at}"
        );
        assert_eq!(
            our_cs.can_be_instantiated_only_once_per_process,
            cs.can_be_instantiated_only_once_per_process
                .unwrap_or(false),
            "{at}"
        );
        let cats: Vec<String> = theirs
            .log_categories
            .as_ref()
            .map(|l| l.categories.iter().map(|c| c.name.clone()).collect())
            .unwrap_or_default();
        assert_eq!(ours.log_categories, cats, "{at}");
        match (&ours.default_experiment, &theirs.default_experiment) {
            (Some(a), Some(b)) => {
                assert_eq!(a.start_time, b.start_time, "{at}");
                assert_eq!(a.stop_time, b.stop_time, "{at}");
                assert_eq!(a.step_size, b.step_size, "{at}");
            }
            (None, None) => {}
            other => panic!("{at}: DefaultExperiment {other:?}"),
        }
        let vars = &theirs.model_variables.variables;
        assert_eq!(ours.variables.len(), vars.len(), "{at}");
        for (a, b) in ours.variables.iter().zip(vars) {
            let what = format!("{at}: {}", a.name);
            assert_eq!(a.name, b.name, "{what}");
            assert_eq!(a.value_reference, b.value_reference, "{what}");
            assert_eq!(a.description, b.description, "{what}");
            assert_eq!(a.causality, causality(&b.causality), "{what}");
            assert_eq!(a.variability, variability(b.variability), "{what}");
            assert_eq!(a.initial, initial(&b.initial), "{what}");
            let start = |s: &Option<String>| s.as_deref().map(str::to_owned);
            match &b.elem {
                fs::ScalarVariableElement::Real(r) => {
                    assert_eq!(a.base_type, BaseType::Real, "{what}");
                    let ours_start =
                        start(&a.start).map(|s| s.parse::<f64>().expect("a Real start"));
                    assert_eq!(
                        ours_start.map(f64::to_bits),
                        r.start.map(f64::to_bits),
                        "{what}: start"
                    );
                    assert_eq!(a.declared_type, r.declared_type, "{what}");
                }
                fs::ScalarVariableElement::Integer(i) => {
                    assert_eq!(a.base_type, BaseType::Integer, "{what}");
                    let ours_start =
                        start(&a.start).map(|s| s.parse::<i32>().expect("an Integer start"));
                    assert_eq!(ours_start, i.start, "{what}: start");
                }
                fs::ScalarVariableElement::Boolean(x) => {
                    assert_eq!(a.base_type, BaseType::Boolean, "{what}");
                    let ours_start = start(&a.start).map(|s| matches!(s.as_str(), "true" | "1"));
                    assert_eq!(ours_start, x.start, "{what}: start");
                }
                fs::ScalarVariableElement::String => {
                    assert_eq!(a.base_type, BaseType::String, "{what}");
                }
                fs::ScalarVariableElement::Enumeration => {
                    assert_eq!(a.base_type, BaseType::Enumeration, "{what}");
                }
            }
        }
        // ModelStructure: the indices (fmi-schema cannot tell dependencies="" from absent, so
        // an empty list on its side is either).
        let outputs = &theirs.model_structure.outputs.unknowns;
        assert_eq!(ours.outputs.len(), outputs.len(), "{at}: Outputs");
        for (a, b) in ours.outputs.iter().zip(outputs) {
            assert_eq!(a.index, b.index as usize, "{at}: Outputs");
            let deps: Vec<usize> = b.dependencies.iter().map(|&d| d as usize).collect();
            assert_eq!(
                a.dependencies.clone().unwrap_or_default(),
                deps,
                "{at}: Outputs"
            );
        }
        let initial_unknowns = &theirs.model_structure.initial_unknowns.unknowns;
        assert_eq!(
            ours.initial_unknowns
                .iter()
                .map(|u| u.index)
                .collect::<Vec<_>>(),
            initial_unknowns
                .iter()
                .map(|u| u.index as usize)
                .collect::<Vec<_>>(),
            "{at}: InitialUnknowns"
        );
    }
}

#[test]
fn the_engine_reads_legal_fmi_2_0_that_fmi_schema_refuses() {
    // Why the engine keeps its own reader: each of these is legal FMI 2.0.
    let base = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}"ROOT>
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"VAR><Real start="0"/>ANN</ScalarVariable>
    <ScalarVariable name="s" valueReference="1" causality="parameter" variability="fixed"><String start="text"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
    let cases = [
        (
            r#" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance""#,
            "",
            "",
        ),
        ("", r#" canHandleMultipleSetPerTimeInstant="true""#, ""),
        ("", "", r#"<Annotations><Tool name="t"/></Annotations>"#),
    ];
    for (root, var, ann) in cases {
        let xml = base
            .replace("ROOT", root)
            .replace("VAR", var)
            .replace("ANN", ann);
        let ours = ModelDescription::parse(&xml).expect("the engine reads it");
        assert_eq!(ours.variables.len(), 2);
        assert_eq!(
            ours.variable("s").and_then(|v| v.start.as_deref()),
            Some("text"),
            "the String start is kept"
        );
        assert!(
            xml.parse::<fs::Fmi2ModelDescription>().is_err(),
            "fmi-schema 0.8 refuses {root}{var}{ann} (if it now reads it, revisit the choice)"
        );
    }
}
