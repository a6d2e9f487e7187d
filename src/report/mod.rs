//! The HTML report: one self-contained page per command (`stability --html`, `run --html`,
//! `run --out DIR` → DIR/report.html, and the route page of [`route`]) that works offline.
//! Everything is inline: the style sheet ([`STYLE`]), our scripts ([`PAGE_SCRIPT`]: hover,
//! the page's self-check; [`VIEWER_SCRIPT`]: the WebGL mode viewer), the plots (SVG from
//! `plotters`, [`crate::stability::plot`], [`profiles`]) and the data as JSON in a
//! `<script type="application/json" id="report-data">` element.
//!
//! Self-check: the page script counts uncaught errors and `console.error` calls, and writes
//! the count and the WebGL viewer's state into `<html data-errors=… data-webgl=…
//! data-ready=…>`, so a headless browser's `--dump-dom` shows whether the page ran cleanly
//! (cli/tests/html_report.rs).

pub mod profiles;
pub mod route;
mod sections;
pub mod shape;
pub mod stability;

pub use stability::{run_page, stability_page};

/// The page's style sheet.
pub const STYLE: &str = include_str!("page.css");
/// Hover for the plots, the error counter and the page's self-check.
pub const PAGE_SCRIPT: &str = include_str!("page.js");
/// The WebGL viewer of [`shape::ModeShape3d`].
pub const VIEWER_SCRIPT: &str = include_str!("viewer.js");

use crate::error::{Error, Result};

/// `text` with `&`, `<`, `>` and `"` escaped for HTML text and attribute values.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `value` as JSON that is safe inside a `<script>` element (no `</`, no U+2028/9).
pub fn script_json<T: serde::Serialize>(value: &T) -> Result<String> {
    let json = serde_json::to_string(value)
        .map_err(|e| Error::Internal(format!("cannot serialise the page data: {e}")))?;
    Ok(json
        .replace("</", "<\\/")
        .replace('\u{2028}', "\\u2028")
        .replace('\u{2029}', "\\u2029"))
}

/// The whole page: `title`, the `body` HTML, the `data` JSON and the scripts.
pub fn page<T: serde::Serialize>(title: &str, body: &str, data: &T) -> Result<String> {
    let data = script_json(data)?;
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\" data-ready=\"0\" data-errors=\"0\" data-webgl=\"none\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n<script>\n{PAGE_SCRIPT}</script>\n</head>\n<body>\n{body}\n<script type=\"application/json\" id=\"report-data\">{data}</script>\n<script>\n{VIEWER_SCRIPT}</script>\n<script>corrugationPage.start();</script>\n</body>\n</html>\n",
        escape(title)
    ))
}

/// A number with `digits` decimals, or "–" when it is not finite (never "NaN" on a page).
pub fn num(value: f64, digits: usize) -> String {
    if value.is_finite() {
        format!("{value:.digits$}")
    } else {
        "–".to_string()
    }
}

/// An optional number (see [`num`]).
pub fn opt_num(value: Option<f64>, digits: usize) -> String {
    value.map_or_else(|| "–".to_string(), |v| num(v, digits))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_cannot_close_its_script_element() {
        let json = script_json(&serde_json::json!({"a": "</script><b>", "b": "\u{2028}"})).unwrap();
        assert!(!json.contains("</"), "{json}");
        assert!(!json.contains('\u{2028}'));
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back["a"], "</script><b>");
    }

    #[test]
    fn a_page_is_one_self_contained_document() {
        let html = page("a <title>", "<p>body</p>", &serde_json::json!({"x": 1})).unwrap();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<title>a &lt;title&gt;</title>"));
        assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
        assert_eq!(num(f64::NAN, 2), "–");
        assert_eq!(num(1.234, 2), "1.23");
    }
}
