//! `slhap report --out DIR`: the pipeline's report as an HTML page, with
//! every figure of the earlier commands and links to the recordings.

use crate::args::PipelineArgs;
use crate::pipeline::Outcome;
use clap::Args;
use std::fmt::Write as _;

/// Arguments of `slhap report`: those of `slhap pipeline`; `--out` is where
/// the page (`index.html`), its figures and the recordings go.
#[derive(Args)]
pub struct ReportArgs {
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// Runs `slhap report`.
pub fn run(a: ReportArgs) -> anyhow::Result<()> {
    let a = a.pipeline;
    let outcome = crate::pipeline::run_pipeline(&a, true)?;
    let page = a.out.join("index.html");
    crate::output::write_file("--out", &page, html(&outcome)?)?;
    let json = a.out.join("report.json");
    crate::output::write_file("--out", &json, serde_json::to_string_pretty(&outcome.json)?)?;
    if a.common.json {
        println!("{}", serde_json::to_string_pretty(&outcome.json)?);
    } else {
        println!();
        println!(
            "wrote {} ({} figures, {} recordings linked) and {}",
            page.display(),
            outcome.figures.len(),
            outcome.recordings.len(),
            json.display()
        );
    }
    Ok(())
}

/// Escapes text for HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A relative path as a URL path (forward slashes).
fn href(p: &std::path::Path) -> String {
    p.components().map(|c| c.as_os_str().to_string_lossy().to_string()).collect::<Vec<_>>().join("/")
}

/// The page: the stages and their times, each stage's printed report, the figures, the recordings.
fn html(o: &Outcome) -> Result<String, std::fmt::Error> {
    let mut h = String::new();
    writeln!(h, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>slhap pipeline report</title>")?;
    writeln!(
        h,
        "<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}pre{{background:#f6f6f6;padding:.8em;overflow-x:auto}}figure{{margin:1.5em 0}}img{{max-width:100%;border:1px solid #ddd}}td,th{{padding:.2em .8em;text-align:left}}</style>\n</head>\n<body>"
    )?;
    writeln!(h, "<h1>slhap pipeline report</h1>")?;
    writeln!(h, "<h2>Stages</h2>\n<table>\n<tr><th>stage</th><th>seconds</th></tr>")?;
    for (name, secs) in &o.stages {
        writeln!(h, "<tr><td>{}</td><td>{secs:.2}</td></tr>", escape(name))?;
    }
    writeln!(h, "</table>")?;
    for s in &o.sections {
        writeln!(h, "<h2>{}</h2>\n<pre>{}</pre>", escape(&s.title), escape(&s.text))?;
    }
    writeln!(h, "<h2>Figures</h2>")?;
    for f in &o.figures {
        let src = escape(&href(&f.file));
        writeln!(
            h,
            "<figure><a href=\"{src}\"><img src=\"{src}\" alt=\"{0}\"></a><figcaption>{0}</figcaption></figure>",
            escape(&f.caption)
        )?;
    }
    writeln!(h, "<h2>Recordings</h2>\n<p>MCAP files; open them in Foxglove.</p>\n<ul>")?;
    for r in &o.recordings {
        let link = escape(&href(r));
        writeln!(h, "<li><a href=\"{link}\">{link}</a></li>")?;
    }
    writeln!(h, "</ul>\n</body>\n</html>")?;
    Ok(h)
}
