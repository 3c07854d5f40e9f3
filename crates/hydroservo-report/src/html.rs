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
    /// Everything embedded: each figure's desktop and phone PNG by stem.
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
        let (desktop, phone, svg) = match self {
            Links::Files => (
                format!("{}.png", esc(&f.stem)),
                format!("{}.phone.png", esc(&f.stem)),
                format!(" (<a href=\"{}.svg\">SVG</a>)", esc(&f.stem)),
            ),
            Links::SingleFile(images) => {
                let (d, p) = images.get(&f.stem).map_or((&[][..], &[][..]), |(d, p)| (d.as_slice(), p.as_slice()));
                (data_uri(d), data_uri(p), String::new())
            }
        };
        format!(
            "<figure id=\"fig-{id}\"><picture><source media=\"(max-width: 700px)\" srcset=\"{phone}\" width=\"{pw}\" height=\"{ph}\">\
             <img src=\"{desktop}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\"></picture><figcaption>{cap}{svg}</figcaption></figure>\n",
            id = esc(&f.stem.replace('/', "-")),
            pw = f.phone.0,
            ph = f.phone.1,
            w = f.desktop.0,
            h = f.desktop.1,
            alt = esc(&f.caption),
            cap = esc(&f.caption),
        )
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
