//! `documentation/index.html` of an FMU, from its variables table: the title and description,
//! the FMU crate's hand-written HTML fragment ([`crate::InterfaceBuilder::documentation`]:
//! what the model does, its bad-input policy, how to couple it), the layer's own policy for
//! every FMU (statuses, state machine, saved states), and every variable grouped by causality
//! with its type, variability, start value, unit and description — generated, so the page
//! never disagrees with `modelDescription.xml`.
//!
//! [`write_description`] writes both files of one FMU (the `describe` binary of each FMU
//! crate calls it; `harness pack` packs what it writes).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::model::{Context, Model};
use crate::variables::{Causality, Interface, Start, Variable};
use crate::xml;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn start_text(v: &Variable) -> String {
    if let (Some(e), Start::Integer(Some(x))) = (&v.enumeration, &v.start) {
        return format!("{} ({x})", e.item(*x).unwrap_or("?"));
    }
    match &v.start {
        Start::Real(Some(x)) => xml::fmt_real(*x),
        Start::Integer(Some(x)) => x.to_string(),
        Start::Boolean(Some(x)) => x.to_string(),
        Start::String(Some(s)) => format!("\"{s}\""),
        _ => String::new(),
    }
}

/// What every FMU of this layer does, whatever its model (the export layer's guarantees).
const LAYER_POLICY: &str = r#"<h2>FMI behaviour common to every qddot FMU</h2>
<ul>
<li>A call outside the states the FMI 2.0 state machine allows for it returns <code>fmi2Error</code> with a message naming the call and the state; three documented leniencies: inputs may be set before <code>fmi2SetupExperiment</code>, outputs may be read during Initialization Mode, and <code>fmi2Terminate</code> is accepted after an error.</li>
<li>An unknown or wrong-type value reference, a NULL array with a non-zero count, <code>h &le; 0</code> or non-finite, a step past the stop time, or a <code>currentCommunicationPoint</code> off the FMU's time by more than a relative 1e-9: <code>fmi2Error</code>, with a log message naming what was wrong; the instance's values are kept.</li>
<li>A non-finite value for a variable marked <i>finite values only</i> below is refused: by <code>fmi2SetReal</code> for an input (<code>fmi2Error</code>, the old value kept), at initialization for a parameter (naming it).</li>
<li>The instance never crashes its host: a panic inside the model is caught at the C boundary, logged, and returned as <code>fmi2Error</code> (<code>NULL</code> from <code>fmi2Instantiate</code>).</li>
<li><code>fmi2Instantiate</code> refuses a GUID other than the one below (the GUID is a hash of the variables table).</li>
<li>Messages go to the master's logger with the format <code>"%s"</code>, the master's <code>componentEnvironment</code>, the instance name and one of the log categories below; errors are always logged, call traces only with <code>loggingOn</code> and category <code>logCalls</code>.</li>
<li>FMU states can be got, set, serialised and de-serialised; a serialised state carries a version, the GUID and a checksum, and one from another FMU or build is refused.</li>
</ul>
"#;

/// `documentation/index.html` for `interface`.
pub fn render_html(interface: &Interface) -> String {
    let mut s = String::new();
    let id = esc(&interface.model_identifier);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:1em auto;padding:0 1em}}\
         table{{border-collapse:collapse;font-size:90%}}\
         td,th{{border:1px solid #aaa;padding:2px 6px;text-align:left;vertical-align:top}}\
         code{{white-space:nowrap}}</style>\n</head>\n<body>\n<h1>{id}</h1>\n<p>{}</p>\n",
        esc(&interface.description)
    );
    let _ = writeln!(
        s,
        "<ul>\n<li>FMI 2.0 Co-Simulation, modelIdentifier <code>{id}</code></li>\n\
         <li>GUID <code>{}</code></li>",
        esc(interface.guid())
    );
    if let Some(d) = interface.default_experiment {
        let _ = writeln!(
            s,
            "<li>Default experiment: {} s to {} s, step {} s</li>",
            xml::fmt_real(d.start_time),
            xml::fmt_real(d.stop_time),
            xml::fmt_real(d.step_size)
        );
    }
    let _ = writeln!(s, "<li>{} variables</li>\n</ul>", interface.variables.len());
    s.push_str(&interface.documentation);
    if !interface.documentation.ends_with('\n') {
        s.push('\n');
    }
    s.push_str(LAYER_POLICY);
    s.push_str("<p>Log categories: ");
    let cats: Vec<String> = crate::variables::LOG_CATEGORIES
        .iter()
        .map(|c| format!("<code>{}</code> ({})", esc(c.name), esc(c.description)))
        .collect();
    s.push_str(&cats.join(", "));
    s.push_str(".</p>\n");
    let types = interface.enumeration_types();
    if !types.is_empty() {
        s.push_str(
            "<h2>Choices (Enumerations)</h2>\n<p>Each is an FMI Enumeration: set it with \
             <code>fmi2SetInteger</code> to an item's value (or by the item's name in tools \
             that show enumerations); any other value is refused.</p>\n",
        );
        for e in types {
            let _ = writeln!(
                s,
                "<h3><code>{}</code>: {}</h3>\n<table>\n<tr><th>value</th><th>item</th><th>description</th></tr>",
                esc(&e.name),
                esc(&e.description)
            );
            for (k, (n, d)) in e.items.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>",
                    k + 1,
                    esc(n),
                    esc(d)
                );
            }
            s.push_str("</table>\n");
        }
    }
    s.push_str("<h2>Variables</h2>\n");
    let groups = [
        (Causality::Parameter, "Parameters"),
        (Causality::CalculatedParameter, "Calculated parameters"),
        (Causality::Input, "Inputs"),
        (Causality::Output, "Outputs"),
        (Causality::Local, "Local variables"),
        (Causality::Independent, "Independent variable"),
    ];
    for (causality, title) in groups {
        let vars: Vec<&Variable> = interface
            .variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if vars.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            "<h3>{title} ({})</h3>\n<table>\n<tr><th>name</th><th>type</th><th>variability</th>\
             <th>start</th><th>unit</th><th>description</th></tr>",
            vars.len()
        );
        for v in vars {
            let _ = writeln!(
                s,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&v.name),
                v.enumeration.as_ref().map_or_else(
                    || v.start.base_type().to_string(),
                    |e| format!("Enumeration {}", esc(&e.name))
                ),
                v.variability,
                esc(&start_text(v)),
                esc(v.unit.as_deref().unwrap_or("")),
                esc(&v.description)
                    + if v.finite_only {
                        " <i>Finite values only.</i>"
                    } else {
                        ""
                    },
            );
        }
        s.push_str("</table>\n");
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// Writes `dir/modelDescription.xml` and `dir/documentation/index.html` for `interface`.
///
/// # Errors
/// A file that cannot be written, naming it.
pub fn write_description(interface: &Interface, dir: &Path) -> Result<(), String> {
    let docs = dir.join("documentation");
    std::fs::create_dir_all(&docs).map_err(|e| format!("{}: {e}", docs.display()))?;
    for (path, text) in [
        (dir.join("modelDescription.xml"), xml::render(interface)),
        (docs.join("index.html"), render_html(interface)),
    ] {
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// `main` of an FMU crate's `describe` binary: `--out DIR [--resources DIR]` writes
/// DIR/modelDescription.xml and DIR/documentation/index.html of the interface an instance of
/// `M` has when its resources are in the `--resources` directory (the default robot's without
/// one: [`Model::interface`] with an empty [`Context`]). What `harness pack` packs.
pub fn describe_main<M: Model>() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (dir, resources) = match args.as_slice() {
        [flag, dir] if flag == "--out" => (dir, None),
        [flag, dir, rflag, res] if flag == "--out" && rflag == "--resources" => {
            (dir, Some(PathBuf::from(res)))
        }
        _ => {
            eprintln!(
                "usage: describe --out DIR [--resources DIR]  (writes DIR/modelDescription.xml \
                 and DIR/documentation/index.html of the FMU with those resources)"
            );
            return std::process::ExitCode::from(2);
        }
    };
    let ctx = Context {
        instance_name: "describe".to_owned(),
        resource_dir: resources,
    };
    let interface = match M::interface(&ctx) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("error: {}", e.message);
            return std::process::ExitCode::from(2);
        }
    };
    match write_description(interface, Path::new(dir)) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{InterfaceBuilder, Var};

    #[test]
    fn every_variable_is_listed_once_under_its_causality_and_html_is_escaped() {
        let mut b = InterfaceBuilder::new("Doc<Test>", "a & b");
        b.documentation("<h2>What it does</h2><p>x</p>");
        b.reals(2, |i| Var::real_input(format!("u[{i}]"), 0.0).unit("rad"));
        b.real(Var::real_output("y").unit("rad/s").description("y < 1"));
        b.string(Var::string_parameter("mode", "a\"b"));
        let i = InterfaceBuilder::build(b);
        let html = render_html(&i);
        for name in ["u[1]", "u[2]", "y", "mode"] {
            assert_eq!(
                html.matches(&format!("<code>{name}</code>")).count(),
                1,
                "{name}"
            );
        }
        assert!(html.contains("<h3>Inputs (2)</h3>"));
        assert!(html.contains("<h3>Outputs (1)</h3>"));
        assert!(html.contains("<h3>Parameters (1)</h3>"));
        assert!(!html.contains("Local variables"));
        assert!(html.contains("Doc&lt;Test&gt;") && html.contains("a &amp; b"));
        assert!(html.contains("y &lt; 1") && html.contains("&quot;a&quot;b&quot;"));
        assert!(html.contains("<h2>What it does</h2>"));
        assert!(html.contains(i.guid()));
    }
}
