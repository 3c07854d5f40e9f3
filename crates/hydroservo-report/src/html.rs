//! HTML shared by the pages: figures and file links (beside the page, or
//! embedded for a page that travels alone), table heads that print repeats.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::format::esc;

/// A figure of the report: file stem (PNGs and SVG beside the report),
/// caption and pixel sizes of its desktop and phone PNGs.
#[derive(Debug, Clone)]
pub struct FigureRef {
    /// The figure's path without extension, relative to the report
    /// (`fig2-flpc-sim/position`): `.png`, `.phone.png` and `.svg` follow it.
    pub stem: String,
    /// The caption, also the image's alternative text.
    pub caption: String,
    /// `(width, height)` of the desktop PNG \[px\].
    pub desktop: (u32, u32),
    /// `(width, height)` of the phone PNG \[px\].
    pub phone: (u32, u32),
}

/// How the report refers to its figures and files.
#[derive(Debug, Clone)]
pub enum Links {
    /// Files beside the report.
    Files,
    /// Everything embedded: each figure's desktop and phone PNG by stem
    /// (the page embeds the desktop one).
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
    /// the desktop one, to stay small.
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
                let desktop = images.get(&f.stem).map_or(&[][..], |(d, _)| d.as_slice());
                format!(
                    "<img src=\"{}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\" loading=\"lazy\" decoding=\"async\">\
                     <figcaption>{alt}{note}</figcaption>",
                    data_uri(desktop)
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
}
