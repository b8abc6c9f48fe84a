//! The HTML page: a template with the scene JSON, three.js (as text, imported from a blob
//! URL at load time) and the view script, all inline — one file that works offline.
//!
//! The view script `assets/view.js` holds the drawing of guide pulleys in blocks
//!
//! ```text
//! //#if pulleys …      lines only in pages of robots with pulleys
//! //#else …            (optional) lines only in pages of robots without
//! //#end
//! ```
//!
//! which [`view_script`] resolves (no nesting; the marker lines themselves are dropped): a
//! robot without pulleys gets exactly the script it got before pulleys were drawn.

use crate::Scene;

const TEMPLATE: &str = include_str!("../assets/page.html");
const CSS: &str = include_str!("../assets/view.css");
const VIEW_JS: &str = include_str!("../assets/view.js");
/// three.js r170 (`build/three.module.min.js` of the npm package `three@0.170.0`, MIT; the
/// last release that ships a single minified module file). Licence: `assets/three/LICENSE`.
const THREE_JS: &str = include_str!("../assets/three/three.module.min.js");

/// The version of the embedded three.js.
pub const THREE_VERSION: &str = "0.170.0";

/// The complete page for `scene`.
pub fn html(scene: &Scene) -> String {
    let title = escape(if scene.meta().labels.title.is_empty() {
        &scene.meta().robot
    } else {
        &scene.meta().labels.title
    });
    let scene_json = scene.to_json();
    let pulleys = scene.meta().cables.iter().any(|c| c.pulley.is_some());
    fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("CSS", CSS),
            ("SCENE", &scene_json),
            ("THREE", THREE_JS),
            ("VIEW_JS", &view_script(pulleys)),
        ],
    )
}

/// The view script for a scene with or without guide pulleys: `view.js` with its `//#if
/// pulleys` blocks resolved (module docs).
pub fn view_script(pulleys: bool) -> String {
    #[derive(PartialEq)]
    enum Part {
        Both,
        Pulleys,
        NoPulleys,
    }
    let mut part = Part::Both;
    let mut out = String::with_capacity(VIEW_JS.len());
    for line in VIEW_JS.split_inclusive('\n') {
        let marker = line.trim_start();
        if marker.starts_with("//#if pulleys") {
            part = Part::Pulleys;
        } else if marker.starts_with("//#else") {
            part = Part::NoPulleys;
        } else if marker.starts_with("//#end") {
            part = Part::Both;
        } else if part == Part::Both || (part == Part::Pulleys) == pulleys {
            out.push_str(line);
        }
    }
    out
}

/// `page` (from [`html`]) inside an `<iframe srcdoc>` of the given height, to embed the view
/// in another HTML document.
pub fn iframe(page: &str, title: &str, height_px: u32) -> String {
    format!(
        "<iframe title=\"{}\" style=\"width:100%;height:{height_px}px;border:1px solid #ccc;border-radius:6px\" srcdoc=\"{}\"></iframe>",
        escape(title),
        escape(page)
    )
}

/// HTML-escapes `&`, `<`, `>` and `"`.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + s.len() / 8);
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Replaces each `{{NAME}}` of `template` by its value; the values are not scanned again.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let total: usize = values.iter().map(|(_, v)| v.len()).sum();
    let mut out = String::with_capacity(template.len() + total);
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        match after.find("}}").and_then(|end| {
            let name = &after[..end];
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| (v, end))
        }) {
            Some((v, end)) => {
                out.push_str(v);
                rest = &after[end + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_scripts_cannot_end_their_script_element() {
        // Inside <script>, only `</script` (any case) ends the element, and `<!--` can
        // start an escaped state: neither may occur in the inline texts.
        for (name, text) in [("three.js", THREE_JS), ("view.js", VIEW_JS)] {
            let lower = text.to_ascii_lowercase();
            assert!(!lower.contains("</script"), "{name} contains </script");
            assert!(!lower.contains("<!--"), "{name} contains <!--");
        }
        assert!(THREE_JS.contains(&format!("const t=\"{}\"", &THREE_VERSION[2..5])));
    }

    #[test]
    fn pulley_blocks_are_balanced_and_resolved() {
        // Every block opens with `//#if pulleys`, has at most one `//#else`, and closes.
        let mut open = None;
        for (k, line) in VIEW_JS.lines().enumerate() {
            let m = line.trim_start();
            if m.starts_with("//#if") {
                assert!(m.starts_with("//#if pulleys"), "line {}: {m}", k + 1);
                assert!(open.is_none(), "line {}: nested block", k + 1);
                open = Some(false);
            } else if m.starts_with("//#else") {
                assert_eq!(open, Some(false), "line {}: stray or second #else", k + 1);
                open = Some(true);
            } else if m.starts_with("//#end") {
                assert!(open.is_some(), "line {}: #end without #if", k + 1);
                open = None;
            } else {
                assert!(!m.starts_with("//#"), "line {}: unknown marker {m}", k + 1);
            }
        }
        assert!(open.is_none(), "unclosed block");
        let (with, without) = (view_script(true), view_script(false));
        for s in [&with, &without] {
            assert!(!s.contains("//#"), "a marker is left");
        }
        assert!(with.contains("pulleyData") && !without.contains("pulleyData"));
        assert!(
            without.contains("Pulley hook (issue #16)"),
            "the old script"
        );
    }

    #[test]
    fn fill_replaces_known_names_once() {
        let out = fill("a{{X}}b{{Y}}c{{Z}}", &[("X", "{{Y}}"), ("Y", "2")]);
        assert_eq!(out, "a{{Y}}b2c{{Z}}");
    }

    #[test]
    fn escape_covers_attribute_and_text_specials() {
        assert_eq!(
            escape(r#"<a href="x">&</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;"
        );
    }
}
