//! The HTML page: markup, the inline style sheet and script (`viewer.css`,
//! `viewer.js`, written for this crate, no third-party code) and the run data
//! as JSON in a `<script type="application/json">` element. A
//! Content-Security-Policy forbids every network request.

use super::data::RunData;
use serde::Serialize;

/// The style sheet.
const CSS: &str = include_str!("viewer.css");
/// The script.
const JS: &str = include_str!("viewer.js");

/// The JSON document embedded in the page.
#[derive(Debug, Serialize)]
pub struct PageData<'a> {
    /// Format version of this document.
    pub version: u32,
    /// One or two runs.
    pub runs: &'a [RunData],
}

/// Escape text for HTML element content and attribute values.
pub fn html_escape(s: &str) -> String {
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

/// JSON safe inside a `<script>` element: `<` is written as `\u003c`, so no
/// string in the data can close the element.
pub fn script_json(data: &PageData) -> String {
    // Serialising plain data (strings, numbers, vectors) cannot fail.
    let json = serde_json::to_string(data).unwrap_or_else(|_| "{}".into());
    json.replace('<', "\\u003c")
}

/// The complete page for `runs`.
pub fn page(runs: &[RunData]) -> String {
    let title = runs
        .iter()
        .map(|r| html_escape(&r.label))
        .collect::<Vec<_>>()
        .join(" vs ");
    let data = script_json(&PageData { version: 1, runs });
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} – compound view</title>
<style>{CSS}</style>
</head>
<body>
<header><h1>{title}</h1><span id="legend"></span></header>
<main>
<section id="stage">
<canvas id="scene" width="800" height="560" aria-label="machine"></canvas>
<div id="controls">
<button id="play" title="play / pause (space)">play</button>
<button id="prev" title="previous frame (←)">&lt; frame</button>
<button id="next" title="next frame (→)">frame &gt;</button>
<input id="slider" type="range" min="0" max="1000" value="0" aria-label="time">
<span id="time">t = 0.000 s</span>
<label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option></select></label>
<label><input id="names" type="checkbox"> names</label>
<label><input id="frames" type="checkbox"> frames</label>
<label id="overlay-box"><input id="overlay" type="checkbox" checked> overlay</label>
<button id="reset" title="reset the camera">reset view</button>
</div>
<p id="hint"></p>
<div id="limits"></div>
</section>
<section id="side">
<div id="charts"></div>
<h2>metrics</h2>
<table id="metrics"></table>
<h2>run</h2>
<table id="summary"></table>
</section>
</main>
<div id="tip" hidden></div>
<script type="application/json" id="view-data">{data}</script>
<script>{JS}</script>
</body>
</html>
"#
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_closes_no_element() {
        assert_eq!(html_escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let runs: Vec<RunData> = vec![];
        let j = script_json(&PageData {
            version: 1,
            runs: &runs,
        });
        assert_eq!(j, r#"{"version":1,"runs":[]}"#);
        let v: serde_json::Value = serde_json::from_str(
            &serde_json::to_string("</script>")
                .unwrap()
                .replace('<', "\\u003c"),
        )
        .unwrap();
        assert_eq!(v, "</script>");
    }
}
