//! `documentation/index.html`: what the FMU models, the platforms it carries, its capabilities, its variables
//! (rendered from the typed variable table, [`crate::model`], from which the model description is generated too,
//! so the two cannot drift apart) and how to run it from fmpy.

use crate::binary::{Checked, Platform};
use crate::model::{DocModel, DocVariable, MODEL_IDENTIFIER};
use crate::xml::Header;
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
        "inputs follow the polynomial given by fmi2SetRealInputDerivatives inside a communication step",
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

const WHAT_IT_MODELS: &str = r#"<h2>What it models</h2>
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
<p>The data files are in <code>resources/</code>: the keyframe sets of <code>vaulter.reference</code>
(<code>reference_vault.csv</code>, <code>retimed_vault.csv</code>, <code>realtime_vault.csv</code> with the
scenario of parameters it was made for on its <code># scenario:</code> line) and the pole profile table of
<code>pole.profile</code> = table (<code>pole_profile.csv</code>: radius, wall and modulus ratios along the pole;
replace it by your pole's stations, the format is in its header); the FMU finds them from the
<code>resourceLocation</code> URI given to <code>fmi2Instantiate</code>.</p>
"#;

fn variable_row(out: &mut String, v: &DocVariable) {
    let _ = writeln!(
        out,
        "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        escape(v.name),
        v.value_reference,
        escape(v.causality),
        escape(v.variability),
        escape(&v.type_name),
        escape(&v.unit),
        escape(&v.start),
        escape(&v.range),
        escape(v.description)
    );
}

/// Picks a parameter and a few outputs by name for the fmpy example, so that the example uses real names.
fn example_names(m: &DocModel) -> (String, Vec<String>) {
    let param = m
        .variables
        .iter()
        .find(|v| v.causality == "parameter" && v.name.ends_with(".E"))
        .or_else(|| {
            m.variables
                .iter()
                .find(|v| v.causality == "parameter" && v.type_name == "Real")
        })
        .map(|v| v.name.to_string())
        .unwrap_or_default();
    let preferred = [
        "vault.hMax",
        "vault.xAtHMax",
        "vault.valid",
        "vault.releaseTime",
    ];
    let mut outs: Vec<String> = preferred
        .iter()
        .filter(|n| m.variables.iter().any(|v| v.name == **n))
        .map(|n| n.to_string())
        .collect();
    if outs.is_empty() {
        outs = m
            .variables
            .iter()
            .filter(|v| v.causality == "output")
            .take(3)
            .map(|v| v.name.to_string())
            .collect();
    }
    (param, outs)
}

fn platform_rows(h: &mut String, binaries: &[Checked]) {
    h.push_str("<h2>Platforms</h2>\n<table>\n<tr><th>Folder</th><th>Binary</th><th>Checked before packing</th></tr>\n");
    for b in binaries {
        let _ = writeln!(
            h,
            "<tr><td><code>binaries/{}</code></td><td><code>{}</code><br>{}</td><td>{}</td></tr>",
            b.platform.folder(),
            escape(&b.platform.entry(MODEL_IDENTIFIER)),
            escape(b.platform.describe()),
            escape(&b.summary())
        );
    }
    h.push_str("</table>\n");
    let missing: Vec<&str> = Platform::ALL
        .iter()
        .filter(|p| !binaries.iter().any(|b| b.platform == **p))
        .map(|p| p.folder())
        .collect();
    if !missing.is_empty() {
        let _ = writeln!(
            h,
            "<p>This FMU carries no binary for {} (it was packed with the host build only; \
             <code>cargo run --release -p fmu-pack -- --all-platforms</code> builds every platform).</p>",
            escape(&missing.join(", "))
        );
    }
    if binaries.iter().any(|b| b.platform == Platform::Darwin64) {
        h.push_str(
            "<p>The macOS binary is cross-built (linked by rust-lld) and checked statically (format, both \
             architectures, the export trie of each slice, the code signature of the arm64 slice); it has not been \
             run on a Mac by the build.</p>\n",
        );
    }
}

/// The whole page.
pub fn index_html(m: &DocModel, header: &Header, binaries: &[Checked]) -> String {
    let mut h = String::new();
    let title = format!(
        "{} — FMI 2.0 Co-Simulation FMU",
        header.root_attr("modelName")
    );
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
</table>
"#,
        title = escape(&title),
        description = escape(header.root_attr("description")),
        fmi = escape(header.root_attr("fmiVersion")),
        id = escape(MODEL_IDENTIFIER),
        guid = escape(header.root_attr("guid")),
        tool = escape(header.root_attr("generationTool")),
        version = escape(header.root_attr("version")),
    );
    platform_rows(&mut h, binaries);

    h.push_str(WHAT_IT_MODELS);

    h.push_str("<h2>Capabilities</h2>\n<table>\n<tr><th>Attribute of &lt;CoSimulation&gt;</th><th>Value</th><th>Meaning</th></tr>\n");
    for (key, value) in &header.co_simulation {
        if key == "modelIdentifier" {
            continue;
        }
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
            escape(key),
            escape(value),
            escape(capability_note(key, value))
        );
    }
    h.push_str("</table>\n<p>Attributes not listed take the FMI 2.0 default (false, or 0 for the derivative order).</p>\n");

    h.push_str("<h2>Default experiment</h2>\n<table>\n");
    for (k, v) in &m.default_experiment {
        let _ = writeln!(h, "<tr><th>{}</th><td>{v:?}</td></tr>", escape(k));
    }
    h.push_str("</table>\n");

    if !m.log_categories.is_empty() {
        h.push_str("<h2>Log categories</h2>\n<p>Enable them with <code>fmi2SetDebugLogging</code>; an unknown category is an error.</p>\n<table>\n<tr><th>Category</th><th>Description</th></tr>\n");
        for (name, desc) in &m.log_categories {
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td></tr>",
                escape(name),
                escape(desc)
            );
        }
        h.push_str("</table>\n");
    }

    if !m.enumerations.is_empty() {
        h.push_str("<h2>Types</h2>\n<table>\n<tr><th>Type</th><th>Base</th><th>Description</th><th>Items</th></tr>\n");
        for t in &m.enumerations {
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
                "<tr><td><code>{}</code></td><td>Enumeration</td><td>{}</td><td>{}</td></tr>",
                escape(t.name),
                escape(t.description),
                items.join("<br>")
            );
        }
        h.push_str("</table>\n");
    }

    if !m.units.is_empty() {
        let units: Vec<String> = m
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
        m.variables.len()
    );
    let groups = [
        ("Parameters", "parameter"),
        ("Calculated parameters", "calculatedParameter"),
        ("Inputs", "input"),
        ("Outputs", "output"),
    ];
    for (title, causality) in groups {
        let vars: Vec<&DocVariable> = m
            .variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if vars.is_empty() {
            continue;
        }
        let _ = writeln!(h, "<h3>{title}</h3>");
        h.push_str("<table>\n<tr><th>Name</th><th>VR</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit</th><th>Start</th><th>Range</th><th>Description</th></tr>\n");
        for v in vars {
            variable_row(&mut h, v);
        }
        h.push_str("</table>\n");
    }
    let others: Vec<&DocVariable> = m
        .variables
        .iter()
        .filter(|v| !groups.iter().any(|(_, c)| *c == v.causality))
        .collect();
    if !others.is_empty() {
        h.push_str("<h3>Other</h3>\n<table>\n<tr><th>Name</th><th>VR</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit</th><th>Start</th><th>Range</th><th>Description</th></tr>\n");
        for v in others {
            variable_row(&mut h, v);
        }
        h.push_str("</table>\n");
    }

    let (param, outs) = example_names(m);
    let stop = m.default_experiment[1].1;
    let outs_py: Vec<String> = outs.iter().map(|o| format!("'{o}'")).collect();
    let mut example = String::new();
    let _ = writeln!(example, "from fmpy import simulate_fmu\n");
    if param.is_empty() {
        let _ = writeln!(
            example,
            "result = simulate_fmu('PoleVault.fmu', stop_time={stop:?},"
        );
    } else {
        let _ = writeln!(
            example,
            "result = simulate_fmu('PoleVault.fmu', stop_time={stop:?},\n                      start_values={{'{param}': 40e9}},"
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
        "<h2>Using it from fmpy</h2>\n<pre><code>{}</code></pre>\n<p>Check it with <code>fmpy validate PoleVault.fmu</code>. \
         The low-level API (<code>fmpy.fmi2.FMU2Slave</code>) gives access to FMU states, serialization, input \
         derivatives and debug logging.</p>\n",
        escape(&example)
    );
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model;

    fn linux(glibc: &str) -> Checked {
        let v = crate::binary::GlibcVersion::parse(glibc).unwrap();
        Checked {
            platform: Platform::Linux64,
            format: "ELF",
            architectures: vec![object::Architecture::X86_64],
            exports: crate::FMI2_CS_FUNCTIONS
                .iter()
                .map(|s| s.to_string())
                .collect(),
            glibc: Some(crate::binary::GlibcNeeds {
                versions: [v].into_iter().collect(),
                symbols: Default::default(),
            }),
            min_macos: vec![],
            install_name: None,
        }
    }

    fn render(binaries: &[Checked]) -> (model::DocModel, String) {
        let m = model::doc_model::<polevault_fmu::PoleVault>();
        let xml = model::model_description_xml();
        let header = crate::xml::validate(&xml, model::MODEL_IDENTIFIER, model::GUID).unwrap();
        let page = index_html(&m, &header, binaries);
        (m, page)
    }

    #[test]
    fn page_lists_every_variable_of_the_table() {
        let (m, page) = render(&[linux("2.17")]);
        for v in &m.variables {
            assert!(
                page.contains(&format!(
                    "<tr><td><code>{}</code></td><td>{}</td>",
                    escape(v.name),
                    v.value_reference
                )),
                "{}",
                v.name
            );
            assert!(page.contains(&escape(v.description)), "{}", v.name);
        }
        for (cat, _) in &m.log_categories {
            assert!(page.contains(cat));
        }
        assert!(page.contains("canSerializeFMUstate"));
        assert!(page.contains("simulate_fmu"));
        assert!(page.contains("&#39;pole.E&#39;: 40e9"));
        assert!(page.contains("result[&#39;vault.hMax&#39;]"));
        assert!(page.contains("stop_time=2.5"));
        assert!(page.contains("Drücker"));
        assert!(page.starts_with("<!DOCTYPE html>"));
        assert!(page.trim_end().ends_with("</html>"));
    }

    #[test]
    fn page_lists_the_platforms_present() {
        let (_, page) = render(&[linux("2.17")]);
        assert!(page.contains("<code>binaries/linux64/PoleVault.so</code>"));
        assert!(page.contains("needs glibc &gt;= 2.17"));
        assert!(page.contains("no binary for win64, darwin64"));
        assert!(!page.contains("PoleVault.dll"));
        let mut win = linux("2.17");
        win.platform = Platform::Win64;
        win.format = "PE";
        win.glibc = None;
        let mut mac = win.clone();
        mac.platform = Platform::Darwin64;
        mac.format = "Mach-O universal";
        mac.architectures.push(object::Architecture::Aarch64);
        mac.min_macos = vec!["10.12.0 (x86-64)".into(), "11.0.0 (arm64)".into()];
        let (_, page) = render(&[linux("2.14"), win, mac]);
        assert!(page.contains("<code>binaries/win64/PoleVault.dll</code>"));
        assert!(page.contains("<code>binaries/darwin64/PoleVault.dylib</code>"));
        assert!(page.contains("x86-64 + arm64"));
        assert!(page.contains("checked statically"));
        assert!(!page.contains("carries no binary"));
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
