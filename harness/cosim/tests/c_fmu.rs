//! The FFI path end to end: the hand-written C FMU (tests/fixtures/c-fmu) built by the test,
//! zipped, loaded through `cosim::fmi` and run by the master, alone and in an SSP.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

mod common;

use common::{Ramp, build_c_fmu};
use cosim::fmi::{FUNCTION_NAMES, Fmu, LoadError};
use cosim::master::ParameterValue;
use cosim::ssp::{Ssd, write_ssp_zip};
use cosim::system::{RunOptions, SystemError, run_ssp};
use cosim::{
    Component, Connection, Master, MasterConfig, MasterError, Order, Results, Slave, Status,
    StepSchedule,
};

fn c_fmu(dir: &tempfile::TempDir) -> std::path::PathBuf {
    build_c_fmu(dir.path(), &[], |x| x)
}

#[test]
fn loads_resolves_all_functions_and_reads_the_description() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&c_fmu(&dir)).unwrap();
    assert_eq!(FUNCTION_NAMES.len(), 34);
    assert_eq!(fmu.version(), "2.0");
    assert_eq!(fmu.types_platform(), "default");
    let md = fmu.model_description();
    assert_eq!(md.cs_model_identifier(), Some("FirstOrder"));
    assert_eq!(
        md.variable("label").unwrap().start.as_deref(),
        Some("first order")
    );
    assert!(fmu.resource_uri().starts_with("file:///"));
    assert!(fmu.resource_uri().ends_with("/resources"));
}

#[test]
fn a_missing_export_is_a_load_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = build_c_fmu(dir.path(), &["-DOMIT_GET_STRING_STATUS"], |x| x);
    match Fmu::from_file(&path) {
        Err(LoadError::MissingSymbol { symbol, .. }) => assert_eq!(symbol, "fmi2GetStringStatus"),
        other => panic!("expected MissingSymbol, got {other:?}"),
    }
}

#[test]
fn an_undefined_dependency_symbol_fails_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let path = build_c_fmu(dir.path(), &["-DUNDEFINED_DEPENDENCY"], |x| x);
    match Fmu::from_file(&path) {
        Err(LoadError::Library { message, .. }) => {
            assert!(message.contains("qddot_missing_dependency"), "{message}")
        }
        other => panic!("expected a Library error, got {other:?}"),
    }
}

#[test]
fn a_guid_mismatch_fails_instantiate_with_the_fmus_message() {
    let dir = tempfile::tempdir().unwrap();
    let path = build_c_fmu(dir.path(), &[], |x| {
        x.replace("{6f1e3a52-qddot-c-fmu-first-order}", "{wrong}")
    });
    let fmu = Fmu::from_file(&path).unwrap();
    let err = fmu.instantiate("x", false, false).unwrap_err();
    assert_eq!(err.instance, "x");
    assert_eq!(err.error.call, "fmi2Instantiate");
    assert!(err.error.message.contains("wrong GUID {wrong}"), "{err}");
}

#[test]
fn direct_calls_on_every_base_type() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&c_fmu(&dir)).unwrap();
    let mut inst = fmu.instantiate("direct", false, false).unwrap();
    inst.setup_experiment(0.0, Some(1.0)).unwrap();
    inst.set_string(&[0], &["abc"]).unwrap();
    inst.set_real(&[2], &[0.5]).unwrap(); // y0
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.get_string(&[0]).unwrap(), ["abc"]);
    let mut n = [0i32; 2];
    inst.get_integer(&[0, 1], &mut n).unwrap();
    assert_eq!(n, [0, 3], "no step yet; strlen(\"abc\")");
    let mut b = [false];
    inst.get_boolean(&[0], &mut b).unwrap();
    assert!(b[0], "y = y0 = 0.5 > 0");
    inst.set_real(&[0], &[-1.0]).unwrap();
    for k in 0..3 {
        inst.do_step(k as f64 * 0.5, 0.5).unwrap();
    }
    inst.get_integer(&[0, 1], &mut n).unwrap();
    assert_eq!(n[0], 3);
    let mut y = [0.0];
    inst.get_real(&[1], &mut y).unwrap();
    // u = −1 from y(0) = 0.5: y(1.5) = −1 + 1.5·e^(−1.5).
    assert!((y[0] - (-1.0 + 1.5 * (-1.5f64).exp())).abs() < 1e-14);
    inst.get_boolean(&[0], &mut b).unwrap();
    assert!(!b[0]);
    assert!((inst.last_successful_time().unwrap() - 1.5).abs() < 1e-15);
    assert!(!inst.terminated().unwrap());

    // Lengths are checked before anything reaches C.
    let e = inst.get_real(&[0, 1], &mut y).unwrap_err();
    assert!(e.message.contains("lengths must match"), "{e}");
    // An unknown value reference: the FMU's error and its logged message.
    let e = inst.get_real(&[99], &mut y).unwrap_err();
    assert_eq!((e.call, e.status), ("fmi2GetReal", Status::Error));
    assert!(e.message.contains("unknown value reference 99"), "{e}");
    // A wrong communication point is reported with the FMU's message.
    let e = inst.do_step(7.0, 0.5).unwrap_err();
    assert!(
        e.message
            .contains("Expected currentCommunicationPoint = 1.5"),
        "{e}"
    );
    inst.terminate().unwrap();
}

#[test]
fn two_instances_share_one_library_and_outlive_the_fmu_handle() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&c_fmu(&dir)).unwrap();
    let unpacked = fmu.unpacked_dir().to_owned();
    let mut a = fmu.instantiate("a", false, false).unwrap();
    let mut b = fmu.instantiate("b", false, false).unwrap();
    drop(fmu);
    assert!(
        unpacked.join("modelDescription.xml").is_file(),
        "kept while instances live"
    );
    for (inst, y0) in [(&mut a, 1.0), (&mut b, 3.0)] {
        inst.setup_experiment(0.0, None).unwrap();
        inst.set_real(&[2], &[y0]).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        inst.do_step(0.0, 1.0).unwrap();
    }
    let (mut ya, mut yb) = ([0.0], [0.0]);
    a.get_real(&[1], &mut ya).unwrap();
    b.get_real(&[1], &mut yb).unwrap();
    assert!((ya[0] - (-1f64).exp()).abs() < 1e-15 && (yb[0] - 3.0 * (-1f64).exp()).abs() < 1e-15);
    drop((a, b));
    assert!(
        !unpacked.exists(),
        "the unpacked FMU is removed with the last instance"
    );
}

#[test]
fn instances_can_move_to_another_thread() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&c_fmu(&dir)).unwrap();
    let mut inst = fmu.instantiate("t", false, false).unwrap();
    let y = std::thread::spawn(move || {
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        inst.set_real(&[0], &[1.0]).unwrap();
        inst.do_step(0.0, 2.0).unwrap();
        let mut y = [0.0];
        inst.get_real(&[1], &mut y).unwrap();
        y[0]
    })
    .join()
    .unwrap();
    assert!((y - (1.0 - (-2f64).exp())).abs() < 1e-15);
}

/// The chain src (ramp u = t) → a → b of first-order lags, under Gauss–Seidel: each lag is
/// stepped from t_k with its producer's value at t_{k+1} held over the step.
fn chain_expected(t: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (mut a, mut b) = (vec![0.0], vec![0.0]);
    for k in 1..t.len() {
        let h = t[k] - t[k - 1];
        let ua = t[k];
        a.push(ua + (a[k - 1] - ua) * (-h).exp());
        let ub = a[k];
        b.push(ub + (b[k - 1] - ub) * (-h).exp());
    }
    (a, b)
}

#[test]
fn a_chain_of_c_fmus_matches_the_discrete_solution() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&c_fmu(&dir)).unwrap();
    let components = vec![
        Component {
            slave: Box::new(fmu.instantiate("b", false, false).unwrap()),
            parameters: vec![],
        },
        Component {
            slave: Box::new(fmu.instantiate("a", false, false).unwrap()),
            parameters: vec![],
        },
        Component {
            slave: Box::new(Ramp::new("src", 1.0)),
            parameters: vec![],
        },
    ];
    let connections = [
        Connection {
            from_instance: "a".into(),
            from_variable: "y".into(),
            to_instance: "b".into(),
            to_variable: "u".into(),
        },
        Connection {
            from_instance: "src".into(),
            from_variable: "y".into(),
            to_instance: "a".into(),
            to_variable: "u".into(),
        },
    ];
    let mut m = Master::new(
        components,
        &connections,
        MasterConfig {
            start_time: 0.0,
            stop_time: 2.0,
            schedule: StepSchedule::Fixed(0.01),
            order: Order::GaussSeidel,
            record: vec![
                "a.y".into(),
                "b.y".into(),
                "steps".into(),
                "positive".into(),
            ],
            record_nothing: false,
            progress: false,
        },
    )
    .unwrap();
    assert_eq!(m.order_names(), ["src", "a", "b"]);
    let mut r = m.new_results();
    m.run(&mut r).unwrap();
    let t = r.time();
    let (ea, eb) = chain_expected(&t);
    let (ya, yb) = (r.column("a.y").unwrap(), r.column("b.y").unwrap());
    for k in 0..t.len() {
        assert!(
            (ya[k] - ea[k]).abs() < 1e-13 && (yb[k] - eb[k]).abs() < 1e-13,
            "row {k}"
        );
    }
    assert_eq!(r.column("b.steps").unwrap().last().copied(), Some(200.0));
    assert_eq!(r.column("b.positive").unwrap()[0], 0.0);
    assert_eq!(r.column("b.positive").unwrap()[200], 1.0);
}

fn two_lag_ssd() -> Ssd {
    let xml = format!(
        r#"<ssd:SystemStructureDescription xmlns:ssc="{c}" xmlns:ssd="{d}" xmlns:ssv="{v}" version="1.0" name="lags">
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="first" type="application/x-fmu-sharedlibrary" source="resources/FirstOrder.fmu">
        <ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="y0"><ssv:Real value="1"/></ssv:Parameter>
            <ssv:Parameter name="label"><ssv:String value="hello"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="second" type="application/x-fmu-sharedlibrary" source="resources/FirstOrder.fmu">
        <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="gain"><ssv:Real value="2"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="first" startConnector="y" endElement="second" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#,
        c = cosim::ssp::NS_SSC,
        d = cosim::ssp::NS_SSD,
        v = cosim::ssp::NS_SSV
    );
    Ssd::parse(&xml, None).unwrap()
}

#[test]
fn an_ssp_of_c_fmus_runs_to_csv_in_both_orders() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = c_fmu(&dir);
    let ssp = dir.path().join("lags.ssp");
    write_ssp_zip(&two_lag_ssd(), &[("FirstOrder.fmu".into(), fmu)], &ssp).unwrap();
    let mut runs = Vec::new();
    for order in [Order::GaussSeidel, Order::Jacobi] {
        let csv = dir.path().join(format!("{order:?}.csv"));
        let out = run_ssp(
            &ssp,
            RunOptions {
                schedule: StepSchedule::Fixed(0.1),
                order,
                record: vec![
                    "first.y".into(),
                    "second.y".into(),
                    "second.y_out".into(),
                    "*label_length".into(),
                ],
                ..RunOptions::default()
            },
            &csv,
        )
        .unwrap();
        assert_eq!(out.stats.steps, 10, "stop time from DefaultExperiment");
        let header = std::fs::read_to_string(&csv)
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_owned();
        assert_eq!(
            header,
            r#""time","first.y","first.label_length","second.y","second.label_length","second.y_out""#
        );
        runs.push(Results::read_csv(&csv).unwrap());
    }
    let (gs, jac) = (&runs[0], &runs[1]);
    let t = gs.time();
    // first: u = 0, y0 = 1 → y = e^(−t). second: y0 = 0, input held over each step.
    let y1 = gs.column("first.y").unwrap();
    let (mut e_gs, mut e_jac) = (vec![0.0], vec![0.0]);
    for k in 1..t.len() {
        assert!((y1[k] - (-t[k]).exp()).abs() < 1e-14);
        let f = (-(t[k] - t[k - 1])).exp();
        e_gs.push(y1[k] + (e_gs[k - 1] - y1[k]) * f); // new producer value
        e_jac.push(y1[k - 1] + (e_jac[k - 1] - y1[k - 1]) * f); // previous producer value
    }
    let (y2_gs, y2_jac) = (
        gs.column("second.y").unwrap(),
        jac.column("second.y").unwrap(),
    );
    let y_out = gs.column("second.y_out").unwrap();
    for k in 0..t.len() {
        assert!((y2_gs[k] - e_gs[k]).abs() < 1e-14, "GS row {k}");
        assert!((y2_jac[k] - e_jac[k]).abs() < 1e-14, "Jacobi row {k}");
        assert!(
            (y_out[k] - 2.0 * y2_gs[k]).abs() < 1e-14,
            "gain parameter bound"
        );
    }
    assert_eq!(
        gs.column("first.label_length").unwrap()[0],
        5.0,
        "String parameter \"hello\" bound"
    );
    assert_eq!(
        gs.column("second.label_length").unwrap()[0],
        11.0,
        "start value \"first order\""
    );
}

#[test]
fn an_fmu_error_during_an_ssp_run_is_reported_and_the_csv_kept() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = c_fmu(&dir);
    let mut ssd = two_lag_ssd();
    ssd.components[1]
        .parameters
        .push(("fail_time".into(), ParameterValue::Real(0.25)));
    let ssp = dir.path().join("failing.ssp");
    write_ssp_zip(&ssd, &[("FirstOrder.fmu".into(), fmu)], &ssp).unwrap();
    let csv = dir.path().join("out/results.csv");
    let opts = RunOptions {
        schedule: StepSchedule::Fixed(0.05),
        ..RunOptions::default()
    };
    let err = run_ssp(&ssp, opts, &csv).unwrap_err();
    let SystemError::Run { error, rows, .. } = &err else {
        panic!("{err}")
    };
    let MasterError::Slave {
        instance,
        call,
        status,
        time,
        message,
    } = error
    else {
        panic!("{error}")
    };
    assert_eq!(
        (instance.as_str(), *call, *status),
        ("second", "fmi2DoStep", Status::Error)
    );
    assert!((time - 0.25).abs() < 1e-12);
    // The FMU's printf-style message went through the C shim's vsnprintf ("%%" → "%").
    assert_eq!(
        message,
        "fail_time 0.25 reached at t = 0.25 (100% intended)"
    );
    assert_eq!(*rows, 6);
    let back = Results::read_csv(&csv).unwrap();
    assert_eq!(back.len(), 6);
    assert!((back.time()[5] - 0.25).abs() < 1e-12);
}

#[test]
fn ssp_folders_work_like_zips() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = c_fmu(&dir);
    let folder = dir.path().join("sys");
    std::fs::create_dir_all(folder.join("resources")).unwrap();
    std::fs::copy(&fmu, folder.join("resources/FirstOrder.fmu")).unwrap();
    std::fs::write(folder.join("SystemStructure.ssd"), two_lag_ssd().to_xml()).unwrap();
    let out = run_ssp(
        &folder,
        RunOptions {
            schedule: StepSchedule::Fixed(0.5),
            ..RunOptions::default()
        },
        &dir.path().join("r.csv"),
    )
    .unwrap();
    assert_eq!(out.results.time(), vec![0.0, 0.5, 1.0]);
    assert_eq!(out.order, ["first", "second"]);
}

#[test]
fn an_fmu_instantiable_once_per_process_is_not_instantiated_twice() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build_c_fmu(dir.path(), &[], |x| {
        x.replace(
            "modelIdentifier=\"FirstOrder\"",
            "modelIdentifier=\"FirstOrder\" canBeInstantiatedOnlyOncePerProcess=\"true\"",
        )
    });
    let ssp = dir.path().join("once.ssp");
    write_ssp_zip(&two_lag_ssd(), &[("FirstOrder.fmu".into(), fmu)], &ssp).unwrap();
    let err = run_ssp(&ssp, RunOptions::default(), &dir.path().join("r.csv"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("canBeInstantiatedOnlyOncePerProcess") && err.contains("\"second\""),
        "{err}"
    );
}
