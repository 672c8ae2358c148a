//! A one-page HTML report: a title, a table of key figures and the run's pictures, with links to
//! the data files. Self-contained apart from the images and data it links (relative paths), so
//! the output folder can be zipped and opened anywhere.

use crate::atomic::{write_atomic, IoError};
use std::fmt::Write as _;
use std::path::Path;

/// A figure in the report.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Image file name relative to the report.
    pub file: String,
    /// Caption.
    pub caption: String,
}

/// Escape text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Write `report.html`: `rows` are (label, value) pairs of the key figures, `figures` the pictures
/// in order, `files` (name, description) the data files to link.
pub fn write_report(
    path: &Path,
    title: &str,
    intro: &str,
    rows: &[(String, String)],
    figures: &[Figure],
    files: &[(String, String)],
) -> Result<(), IoError> {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\
body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}}\
table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:4px 10px;text-align:left}}\
td.v{{text-align:right;font-variant-numeric:tabular-nums}}figure{{display:inline-block;margin:0.5em;vertical-align:top;max-width:48%}}\
figure img{{max-width:100%;border:1px solid #ddd}}figcaption{{font-size:90%;color:#555}}</style></head><body>\n<h1>{t}</h1>\n<p>{i}</p>\n",
        t = esc(title),
        i = esc(intro)
    );
    h.push_str("<table>\n");
    for (k, v) in rows {
        let _ = writeln!(
            h,
            "<tr><th>{}</th><td class=\"v\">{}</td></tr>",
            esc(k),
            esc(v)
        );
    }
    h.push_str("</table>\n");
    for f in figures {
        let _ = writeln!(
            h,
            "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1}</figcaption></figure>",
            esc(&f.file),
            esc(&f.caption)
        );
    }
    if !files.is_empty() {
        h.push_str("<h2>Data</h2>\n<ul>\n");
        for (f, d) in files {
            let _ = writeln!(h, "<li><a href=\"{0}\">{0}</a>: {1}</li>", esc(f), esc(d));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("</body></html>\n");
    write_atomic(path, h.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_lists_rows_figures_and_files_with_escaping() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let p = dir.join("report.html");
        write_report(
            &p,
            "Run <1>",
            "intro & more",
            &[("burnt area (ha)".into(), "12.5".into())],
            &[Figure {
                file: "a.png".into(),
                caption: "map".into(),
            }],
            &[("summary.json".into(), "figures".into())],
        )
        .unwrap();
        let h = std::fs::read_to_string(&p).unwrap();
        assert!(h.contains("Run &lt;1&gt;") && h.contains("intro &amp; more"));
        assert!(
            h.contains("<img src=\"a.png\"")
                && h.contains("12.5")
                && h.contains("href=\"summary.json\"")
        );
    }
}
