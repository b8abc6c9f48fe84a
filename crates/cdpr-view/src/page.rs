//! The HTML page: a template with the scene JSON, three.js (as text, imported from a blob
//! URL at load time) and the view script, all inline — one file that works offline.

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
    fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("CSS", CSS),
            ("SCENE", &scene_json),
            ("THREE", THREE_JS),
            ("VIEW_JS", VIEW_JS),
        ],
    )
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
