//! `documentation/index.html`: what the FMU models, its capabilities, its variables (generated from the model
//! description, so it cannot drift from it) and how to run it from fmpy.

use crate::md::{ModelDescription, Variable};
use std::fmt::Write;

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// (attribute, meaning when true or a number > 0, meaning when false or 0).
const CAPABILITY_NOTES: [(&str, &str, &str); 10] = [
    (
        "canHandleVariableCommunicationStepSize",
        "any communication step; fmi2DoStep subdivides it into internal solver steps",
        "the communication step must stay constant",
    ),
    (
        "canInterpolateInputs",
        "inputs vary linearly inside a communication step (fmi2SetRealInputDerivatives)",
        "inputs are held constant over a communication step",
    ),
    (
        "maxOutputDerivativeOrder",
        "highest order fmi2GetRealOutputDerivatives answers",
        "fmi2GetRealOutputDerivatives is not supported",
    ),
    (
        "canRunAsynchronuously",
        "fmi2DoStep may return fmi2Pending",
        "fmi2DoStep always completes before it returns; fmi2CancelStep returns fmi2Error",
    ),
    (
        "canBeInstantiatedOnlyOncePerProcess",
        "only one instance per process",
        "instances are independent and may run in different threads",
    ),
    (
        "canNotUseMemoryManagementFunctions",
        "memory comes from the FMU's own allocator, not the callbacks",
        "memory comes from the callbacks' allocateMemory / freeMemory",
    ),
    (
        "canGetAndSetFMUstate",
        "fmi2GetFMUstate / fmi2SetFMUstate / fmi2FreeFMUstate",
        "FMU states are not supported",
    ),
    (
        "canSerializeFMUstate",
        "self-contained byte form, restorable in a new instance or another process",
        "FMU states cannot be serialized",
    ),
    (
        "providesDirectionalDerivative",
        "fmi2GetDirectionalDerivative",
        "fmi2GetDirectionalDerivative returns fmi2Error",
    ),
    (
        "needsExecutionTool",
        "needs its authoring tool at run time",
        "the FMU is self-contained",
    ),
];

fn capability_note(key: &str, value: &str) -> &'static str {
    let on = !matches!(value.trim(), "false" | "0" | "");
    CAPABILITY_NOTES
        .iter()
        .find(|(k, _, _)| *k == key)
        .map(|(_, t, f)| if on { *t } else { *f })
        .unwrap_or("")
}

fn variable_row(out: &mut String, v: &Variable) {
    let ty = if v.declared_type.is_empty() {
        v.type_name.clone()
    } else {
        format!("{} ({})", v.type_name, v.declared_type)
    };
    let unit = if v.display_unit.is_empty() {
        v.unit.clone()
    } else {
        format!("{} (display {})", v.unit, v.display_unit)
    };
    let _ = writeln!(
        out,
        "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        escape(&v.name),
        escape(&v.value_reference),
        escape(&v.causality),
        escape(&v.variability),
        escape(&ty),
        escape(&unit),
        escape(&v.start),
        escape(&v.description)
    );
}

/// Picks a parameter and a few outputs by name for the fmpy example, so that the example uses real names.
fn example_names(md: &ModelDescription) -> (String, Vec<String>) {
    let param = md
        .variables
        .iter()
        .find(|v| v.causality == "parameter" && v.name.ends_with(".E"))
        .or_else(|| {
            md.variables
                .iter()
                .find(|v| v.causality == "parameter" && v.type_name == "Real")
        })
        .map(|v| v.name.clone())
        .unwrap_or_default();
    let preferred = ["h_max", "x_at_h_max", "valid", "release_time"];
    let mut outs: Vec<String> = preferred
        .iter()
        .filter(|n| md.variables.iter().any(|v| v.name == **n))
        .map(|n| n.to_string())
        .collect();
    if outs.is_empty() {
        outs = md
            .variables
            .iter()
            .filter(|v| v.causality == "output")
            .take(3)
            .map(|v| v.name.clone())
            .collect();
    }
    (param, outs)
}

/// The whole page.
pub fn index_html(md: &ModelDescription) -> String {
    let mut h = String::new();
    let title = format!("{} — FMI 2.0 Co-Simulation FMU", md.model_name);
    let _ = write!(
        h,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; max-width: 75em; margin: 2em auto; padding: 0 1em; line-height: 1.4; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }}
th {{ background: #eee; }}
pre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; }}
</style>
</head>
<body>
<h1>{title}</h1>
<p>{description}</p>
<table>
<tr><th>FMI version</th><td>{fmi}</td></tr>
<tr><th>Model identifier</th><td><code>{id}</code></td></tr>
<tr><th>GUID</th><td><code>{guid}</code></td></tr>
<tr><th>Generation tool</th><td>{tool}</td></tr>
<tr><th>Version</th><td>{version}</td></tr>
<tr><th>Platform</th><td><code>binaries/linux64/{id}.so</code> (x86-64 Linux)</td></tr>
</table>
"#,
        title = escape(&title),
        description = escape(&md.description),
        fmi = escape(&md.fmi_version),
        id = escape(md.model_identifier().unwrap_or("")),
        guid = escape(&md.guid),
        tool = escape(&md.generation_tool),
        version = escape(&md.version),
    );

    h.push_str(
        r#"<h2>What it models</h2>
<p>A planar finite-element simulation of a pole vault after Drücker, Schneider, Ghothra and Bargmann,
"Finite element simulation of pole vaulting", <i>Sports Engineering</i> 21:85–93 (2018). The pole is a
hollow glass-fibre tube modelled with geometrically nonlinear (corotational) beam elements, pinned in the planting
box and integrated implicitly in time. The vaulter is a point mass joined to the upper pole tip by a connector that
enforces the mass's position relative to the tip, in the frame x2–y2 that turns with the pole's tangent at the tip.
In the built-in reference vault that relative position follows the centre of mass of a six-segment body model:
first as a function of the chord angle φ, and after the switch angle as a function of the relative height
h<sub>m,rel</sub> = h<sub>m</sub>/L (paper Eq. 3–4). When h<sub>m,rel</sub> reaches the release value the
connector fails and the mass flies under gravity alone. The FMU reports the running maximum height of the mass
h<sub>max</sub>, its horizontal position relative to the box (a trial is <i>valid</i> when 0 ≤ x ≤ 0.8 m at
h<sub>max</sub>), the release time, chord shortening, forces, energies and their balance, and the pole's shape at
stations along its length. With the motion source set to external, the relative position and the release come
from the FMU's inputs instead, for an external musculoskeletal model or controller.</p>
<p>The reference vault's data file is in <code>resources/</code>; the FMU finds it from the
<code>resourceLocation</code> URI given to <code>fmi2Instantiate</code>.</p>
"#,
    );

    h.push_str("<h2>Capabilities</h2>\n<table>\n<tr><th>Attribute of &lt;CoSimulation&gt;</th><th>Value</th><th>Meaning</th></tr>\n");
    if let Some(cs) = &md.co_simulation {
        for (key, value) in cs {
            if key == "modelIdentifier" {
                continue;
            }
            let note = capability_note(key, value);
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
                escape(key),
                escape(value),
                escape(note)
            );
        }
    }
    h.push_str("</table>\n<p>Attributes not listed take the FMI 2.0 default (false, or 0 for the derivative order).</p>\n");

    if !md.default_experiment.is_empty() {
        h.push_str("<h2>Default experiment</h2>\n<table>\n");
        for (k, v) in &md.default_experiment {
            let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
        }
        h.push_str("</table>\n");
    }

    if !md.log_categories.is_empty() {
        h.push_str("<h2>Log categories</h2>\n<p>Enable them with <code>fmi2SetDebugLogging</code>; an unknown category is an error.</p>\n<table>\n<tr><th>Category</th><th>Description</th></tr>\n");
        for (name, desc) in &md.log_categories {
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td></tr>",
                escape(name),
                escape(desc)
            );
        }
        h.push_str("</table>\n");
    }

    if !md.types.is_empty() {
        h.push_str("<h2>Types</h2>\n<table>\n<tr><th>Type</th><th>Base</th><th>Description</th><th>Items</th></tr>\n");
        for t in &md.types {
            let items: Vec<String> = t
                .items
                .iter()
                .map(|(n, v, d)| {
                    if d.is_empty() {
                        format!("{v} = {}", escape(n))
                    } else {
                        format!("{v} = {} ({})", escape(n), escape(d))
                    }
                })
                .collect();
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&t.name),
                escape(&t.base),
                escape(&t.description),
                items.join("<br>")
            );
        }
        h.push_str("</table>\n");
    }

    if !md.units.is_empty() {
        let units: Vec<String> = md
            .units
            .iter()
            .map(|(u, d)| {
                if d.is_empty() {
                    escape(u)
                } else {
                    format!("{} (display: {})", escape(u), escape(&d.join(", ")))
                }
            })
            .collect();
        let _ = writeln!(h, "<h2>Units</h2>\n<p>{}</p>", units.join("; "));
    }

    let _ = writeln!(
        h,
        "<h2>Variables</h2>\n<p>{} variables. Value references are given for reference only: look variables up by name.</p>",
        md.variables.len()
    );
    let groups = [
        ("Parameters", &["parameter"][..]),
        ("Calculated parameters", &["calculatedParameter"][..]),
        ("Inputs", &["input"][..]),
        ("Outputs", &["output"][..]),
        ("Other", &["local", "independent", ""][..]),
    ];
    for (title, causalities) in groups {
        let vars: Vec<&Variable> = md
            .variables
            .iter()
            .filter(|v| causalities.contains(&v.causality.as_str()))
            .collect();
        if vars.is_empty() {
            continue;
        }
        let _ = writeln!(h, "<h3>{title}</h3>");
        h.push_str("<table>\n<tr><th>Name</th><th>VR</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit</th><th>Start</th><th>Description</th></tr>\n");
        for v in vars {
            variable_row(&mut h, v);
        }
        h.push_str("</table>\n");
    }

    let (param, outs) = example_names(md);
    let stop = md
        .default_experiment
        .get("stopTime")
        .cloned()
        .unwrap_or_else(|| "2".into());
    let outs_py: Vec<String> = outs.iter().map(|o| format!("'{o}'")).collect();
    let mut example = String::new();
    let _ = writeln!(example, "from fmpy import simulate_fmu\n");
    if param.is_empty() {
        let _ = writeln!(
            example,
            "result = simulate_fmu('PoleVault.fmu', stop_time={stop},"
        );
    } else {
        let _ = writeln!(
            example,
            "result = simulate_fmu('PoleVault.fmu', stop_time={stop},\n                      start_values={{'{param}': 40e9}},"
        );
    }
    let _ = writeln!(
        example,
        "                      output=[{}])",
        outs_py.join(", ")
    );
    for o in &outs {
        let _ = writeln!(example, "print('{o} =', result['{o}'][-1])");
    }
    let _ = write!(
        h,
        "<h2>Using it from fmpy</h2>\n<pre><code>{}</code></pre>\n<p>Check it with <code>fmpy validate PoleVault.fmu</code>.\
         The low-level API (<code>fmpy.fmi2.FMU2Slave</code>) gives access to FMU states, serialization, input\
         derivatives and debug logging.</p>\n",
        escape(&example)
    );
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::md;

    #[test]
    fn page_lists_every_variable_escaped() {
        let md = md::parse(&md::tests::sample(md::tests::GUID, "PoleVault")).unwrap();
        let page = index_html(&md);
        for v in &md.variables {
            assert!(
                page.contains(&format!("<code>{}</code>", escape(&v.name))),
                "{}",
                v.name
            );
        }
        assert!(page.contains("Young&#39;s modulus &lt;E&gt;"));
        assert!(page.contains("A pole vault &amp; more"));
        assert!(page.contains("canSerializeFMUstate"));
        assert!(page.contains("logEvents"));
        assert!(page.contains("simulate_fmu"));
        assert!(page.contains("&#39;pole.E&#39;: 40e9"));
        assert!(page.contains("result[&#39;h_max&#39;]"));
        assert!(page.contains("Drücker"));
        assert!(page.starts_with("<!DOCTYPE html>"));
        assert!(page.trim_end().ends_with("</html>"));
    }

    #[test]
    fn capability_notes_follow_the_value() {
        assert_eq!(
            capability_note("providesDirectionalDerivative", "false"),
            "fmi2GetDirectionalDerivative returns fmi2Error"
        );
        assert_eq!(
            capability_note("canGetAndSetFMUstate", "true"),
            "fmi2GetFMUstate / fmi2SetFMUstate / fmi2FreeFMUstate"
        );
        assert_eq!(
            capability_note("maxOutputDerivativeOrder", "0"),
            "fmi2GetRealOutputDerivatives is not supported"
        );
        assert_eq!(capability_note("unknownAttribute", "true"), "");
    }

    #[test]
    fn escape_covers_markup() {
        assert_eq!(escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    }
}
