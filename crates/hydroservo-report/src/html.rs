//! HTML shared by the pages: figures and file links (beside the page, or
//! embedded for a page that travels alone), table heads that print repeats,
//! the contents read from a page's headings, links back to the top.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::format::esc;

/// A figure of the report: file stem (PNGs and SVG beside the report),
/// caption and the CSS sizes its desktop and phone PNGs are shown at (each
/// PNG holds twice as many pixels, for sharp screens).
#[derive(Debug, Clone)]
pub struct FigureRef {
    /// The figure's path without extension, relative to the report
    /// (`fig2-flpc-sim/position`): `.png`, `.phone.png` and `.svg` follow it.
    pub stem: String,
    /// The caption, also the image's alternative text.
    pub caption: String,
    /// `(width, height)` the desktop PNG is shown at \[CSS px\].
    pub desktop: (u32, u32),
    /// `(width, height)` the phone PNG is shown at \[CSS px\].
    pub phone: (u32, u32),
}

/// How the report refers to its figures and files.
#[derive(Debug, Clone)]
pub enum Links {
    /// Files beside the report.
    Files,
    /// Everything embedded: each figure's desktop and phone PNG by stem
    /// (the page embeds the phone one).
    SingleFile(BTreeMap<String, (Vec<u8>, Vec<u8>)>),
}

impl Links {
    /// A link to an output file, or its name where the report travels alone.
    pub fn file(&self, path: &str, text: &str) -> String {
        match self {
            Links::Files => format!("<a href=\"{}\">{}</a>", esc(path), esc(text)),
            Links::SingleFile(_) => esc(text),
        }
    }

    /// A figure with its phone variant, caption and SVG link.
    pub fn figure(&self, f: &FigureRef) -> String {
        self.figure_with(f, "")
    }

    /// A figure whose caption ends with `note`, HTML (links to the claims
    /// it shows). On screen the PNG (phone or desktop by width), loaded
    /// when it nears the viewport; in print the SVG, so that paper gets
    /// vector figures. A page that travels alone embeds one PNG set only,
    /// to stay small: the phone one (800 px with twice the text), shown at
    /// up to 800 CSS px, so that it reads on a desktop and, sharp, on a phone.
    pub fn figure_with(&self, f: &FigureRef, note: &str) -> String {
        let id = esc(&f.stem.replace('/', "-"));
        let alt = esc(&f.caption);
        let (w, h) = f.desktop;
        let body = match self {
            Links::Files => format!(
                "<picture class=\"screen\"><source media=\"(max-width: 700px)\" srcset=\"{stem}.phone.png\" width=\"{pw}\" height=\"{ph}\">\
                 <img src=\"{stem}.png\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\" loading=\"lazy\" decoding=\"async\"></picture>\
                 <img class=\"print\" src=\"{stem}.svg\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\" loading=\"lazy\">\
                 <figcaption>{alt} (<a href=\"{stem}.svg\">SVG</a>){note}</figcaption>",
                stem = esc(&f.stem),
                pw = f.phone.0,
                ph = f.phone.1,
            ),
            Links::SingleFile(images) => {
                let phone = images.get(&f.stem).map_or(&[][..], |(_, p)| p.as_slice());
                let (w, h) = (2 * f.phone.0, 2 * f.phone.1);
                format!(
                    "<img src=\"{}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\" loading=\"lazy\" decoding=\"async\">\
                     <figcaption>{alt}{note}</figcaption>",
                    data_uri(phone)
                )
            }
        };
        format!("<figure id=\"fig-{id}\">{body}</figure>\n")
    }
}

fn data_uri(png: &[u8]) -> String {
    format!("data:image/png;base64,{}", base64(png))
}

/// Standard base64 with padding (RFC 4648).
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n =
            (u32::from(c[0]) << 16) | (u32::from(*c.get(1).unwrap_or(&0)) << 8) | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A table's header row in `<thead>`, so that print repeats it.
pub fn table_head(h: &mut String, cols: &[&str]) {
    h.push_str("<thead><tr>");
    for c in cols {
        let _ = write!(h, "<th scope=\"col\">{c}</th>");
    }
    h.push_str("</tr></thead>\n");
}

/// The contents: every section (`<h2 id>`) with its subsections
/// (`<h3 id>`), read from the page itself so that none is missing.
pub fn toc(body: &str) -> String {
    let mut headings = Vec::new();
    let mut rest = body;
    while let Some(k) = rest.find("<h") {
        rest = &rest[k..];
        let level = rest.as_bytes().get(2).copied();
        let (Some(tag_end), Some(close)) = (rest.find('>'), rest.find("</h")) else { break };
        let id = rest[..tag_end].split_once(" id=\"").and_then(|(_, r)| r.split_once('"')).map(|(id, _)| id);
        if let (Some(level @ (b'2' | b'3')), Some(id), true) = (level, id, tag_end < close) {
            headings.push((level == b'3', id, strip_tags(&rest[tag_end + 1..close])));
        }
        rest = &rest[close.max(1)..];
    }
    let mut h = String::from("<nav id=\"contents\" aria-label=\"contents\"><h2 class=\"toc\">Contents</h2><ol>");
    for (k, (sub, id, text)) in headings.iter().enumerate() {
        let next_sub = headings.get(k + 1).is_some_and(|n| n.0);
        let _ = write!(h, "<li><a href=\"#{id}\">{text}</a>");
        match (sub, next_sub) {
            (false, true) => h.push_str("<ol>"),
            (false, false) | (true, true) => h.push_str("</li>"),
            (true, false) => h.push_str("</li></ol></li>"),
        }
    }
    h.push_str("</ol></nav>\n");
    h
}

fn strip_tags(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut in_tag = false;
    for c in s.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out
}

/// Each section's heading preceded by a link back to the top.
pub fn with_back_to_top(body: &str) -> String {
    body.replace("<h2 id=", "<p class=\"top\"><a href=\"#top\">↑ back to the top</a></p>\n<h2 id=")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }

    #[test]
    fn contents_nest_subsections_and_skip_headings_without_id() {
        let body =
            "<h2 id=\"a\">A</h2><h3 id=\"a1\">A <i>1</i></h3><h3 id=\"a2\">A2</h3><h2>none</h2><h2 id=\"b\">B</h2>";
        let t = toc(body);
        assert!(
            t.contains("<ol><li><a href=\"#a\">A</a><ol><li><a href=\"#a1\">A 1</a></li><li><a href=\"#a2\">A2</a></li></ol></li><li><a href=\"#b\">B</a></li></ol>"),
            "{t}"
        );
        assert!(!t.contains("none"));
        assert_eq!(with_back_to_top(body).matches("href=\"#top\"").count(), 2);
    }
}
