//! Two drawings for the report, generated as SVG: the reference robot to
//! scale from its parameters (the paper's Fig. 1 is a 3-D rendering of the
//! real one) and the AFLSC loop as a block diagram (the paper's Fig. 5).
//!
//! The robot is drawn in the vertical plane at mid stroke of both
//! cylinders, with the arm's pose at the two ends of HSS 1's stroke in
//! outline. Each cylinder's pin on the inner body lies on the ray at
//! `psi = q + phi` clockwise from the outer link, the side where
//! `L = sqrt(a² + b² − 2 a b cos psi)` of model.md section 1.4 holds.

use std::fmt::Write;

use hydroservo::plant::two_link::TwoLinkArm;

type P = (f64, f64);

fn add(p: P, r: f64, angle: f64) -> P {
    (p.0 + r * angle.cos(), p.1 + r * angle.sin())
}

/// The points of one pose: joints, pins, tool centre point.
struct Pose {
    base: P,
    elbow: P,
    tcp: P,
    /// (inner pin, outer pin) of each cylinder.
    pins: [(P, P); 2],
}

fn pose(r: &TwoLinkArm, x: [f64; 2]) -> Pose {
    let q1 = r.mounts[0].joint_angle(x[0]);
    let q2 = r.mounts[1].joint_angle(x[1]);
    let [m1, m2] = [r.mounts[0].params, r.mounts[1].params];
    let base = (0.0, 0.0);
    let elbow = add(base, r.arm.l1, q1);
    let tcp = add(elbow, r.arm.l2, q1 + q2);
    let pin1 = (add(base, m1.a, q1 - (q1 + m1.phi)), add(base, m1.b, q1));
    let pin2 = (add(elbow, m2.a, q1 + q2 - (q2 + m2.phi)), add(elbow, m2.b, q1 + q2));
    Pose { base, elbow, tcp, pins: [pin1, pin2] }
}

/// Maps metres to SVG pixels (y up in metres, down in pixels).
struct View {
    scale: f64,
    x0: f64,
    y1: f64,
    margin: f64,
}

impl View {
    fn p(&self, p: P) -> (f64, f64) {
        (self.margin + (p.0 - self.x0) * self.scale, self.margin + (self.y1 - p.1) * self.scale)
    }
}

fn line(svg: &mut String, v: &View, a: P, b: P, style: &str) {
    let (a, b) = (v.p(a), v.p(b));
    let _ = writeln!(svg, r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" {style}/>"#, a.0, a.1, b.0, b.1);
}

fn pin(svg: &mut String, v: &View, p: P) {
    let p = v.p(p);
    let _ = writeln!(
        svg,
        r##"<circle cx="{:.1}" cy="{:.1}" r="5" fill="#fff" stroke="#000" stroke-width="2"/>"##,
        p.0, p.1
    );
}

fn text(svg: &mut String, v: &View, p: P, dx: f64, dy: f64, s: &str) {
    let p = v.p(p);
    let _ = writeln!(svg, r#"<text x="{:.1}" y="{:.1}">{s}</text>"#, p.0 + dx, p.1 + dy);
}

/// The reference robot to scale, as an SVG document.
pub fn robot_svg(r: &TwoLinkArm, strokes: [f64; 2]) -> String {
    let mid = [0.5 * strokes[0], 0.5 * strokes[1]];
    let poses = [pose(r, mid), pose(r, [0.0, mid[1]]), pose(r, [strokes[0], mid[1]])];
    let pts: Vec<P> = poses
        .iter()
        .flat_map(|p| [p.base, p.elbow, p.tcp, p.pins[0].0, p.pins[0].1, p.pins[1].0, p.pins[1].1])
        .collect();
    let (x0, x1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (x0, x1, y0, y1) = (x0 - 0.05, x1 + 0.12, y0 - 0.12, y1 + 0.08);
    let v = View { scale: 800.0 / (x1 - x0), x0, y1, margin: 20.0 };
    let (w, h) = (800.0 + 2.0 * v.margin, (y1 - y0) * v.scale + 2.0 * v.margin);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.0} {h:.0}" width="{w:.0}" height="{h:.0}" font-family="DejaVu Sans, sans-serif" font-size="15" role="img" aria-label="The reference robot to scale">"#
    );
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    // Outlines: the arm at both ends of HSS 1's stroke.
    for p in &poses[1..] {
        let style = r##"stroke="#999" stroke-width="3" stroke-dasharray="8 6" fill="none""##;
        line(&mut svg, &v, p.base, p.elbow, style);
        line(&mut svg, &v, p.elbow, p.tcp, style);
    }
    let p = &poses[0];
    // Ground under joint 1.
    let g = v.p(p.base);
    let _ = writeln!(
        svg,
        r##"<path d="M{:.1} {:.1} l-18 26 h36 z" fill="#ddd" stroke="#000" stroke-width="2"/>"##,
        g.0, g.1
    );
    for (i, (inner, outer)) in p.pins.iter().enumerate() {
        let l_min = r.mounts[i].params.l_min;
        let d = ((outer.0 - inner.0).powi(2) + (outer.1 - inner.1).powi(2)).sqrt();
        let dir = ((outer.0 - inner.0) / d, (outer.1 - inner.1) / d);
        // Barrel a little shorter than L_min so the rod shows at x_p = 0 too.
        let barrel_end = (inner.0 + 0.85 * l_min * dir.0, inner.1 + 0.85 * l_min * dir.1);
        line(&mut svg, &v, *inner, barrel_end, r##"stroke="#0072b2" stroke-width="16" stroke-linecap="butt""##);
        line(&mut svg, &v, *inner, *outer, r##"stroke="#0072b2" stroke-width="5""##);
        let mid_c = (0.5 * (inner.0 + barrel_end.0), 0.5 * (inner.1 + barrel_end.1));
        text(&mut svg, &v, mid_c, 14.0, 20.0, &format!("HSS {}", i + 1));
        let base = if i == 0 { p.base } else { p.elbow };
        let m = r.mounts[i].params;
        line(&mut svg, &v, base, *inner, r##"stroke="#555" stroke-width="2""##);
        text(&mut svg, &v, *inner, -8.0, 22.0, &format!("a{} = {} m", i + 1, m.a));
        text(&mut svg, &v, *outer, 8.0, 24.0, &format!("b{} = {} m", i + 1, m.b));
    }
    line(&mut svg, &v, p.base, p.elbow, r##"stroke="#000" stroke-width="9" stroke-linecap="round""##);
    line(&mut svg, &v, p.elbow, p.tcp, r##"stroke="#000" stroke-width="7" stroke-linecap="round""##);
    for (inner, outer) in &p.pins {
        pin(&mut svg, &v, *inner);
        pin(&mut svg, &v, *outer);
    }
    pin(&mut svg, &v, p.base);
    pin(&mut svg, &v, p.elbow);
    let t = v.p(p.tcp);
    let _ =
        writeln!(svg, r##"<rect x="{:.1}" y="{:.1}" width="22" height="22" fill="#d55e00"/>"##, t.0 - 11.0, t.1 - 11.0);
    let mid1 = (0.5 * (p.base.0 + p.elbow.0), 0.5 * (p.base.1 + p.elbow.1));
    let mid2 = (0.5 * (p.elbow.0 + p.tcp.0), 0.5 * (p.elbow.1 + p.tcp.1));
    text(&mut svg, &v, mid1, -30.0, -14.0, &format!("l1 = {} m, {} kg", r.arm.l1, r.arm.m1));
    text(&mut svg, &v, mid2, -30.0, -14.0, &format!("l2 = {} m, {} kg", r.arm.l2, r.arm.m2));
    text(&mut svg, &v, p.tcp, -20.0, -20.0, &format!("payload {} kg", r.payload.initial_mass));
    text(&mut svg, &v, p.base, -10.0, 46.0, "joint 1");
    text(&mut svg, &v, p.elbow, -20.0, -16.0, "joint 2");
    // Scale bar of 0.1 m.
    let s0 = (x0 + 0.02, y0 + 0.03);
    line(&mut svg, &v, s0, (s0.0 + 0.1, s0.1), r##"stroke="#000" stroke-width="3""##);
    text(&mut svg, &v, s0, 0.0, -8.0, "0.1 m");
    svg.push_str("</svg>\n");
    svg
}

/// Width of the block diagram \[px\]: it is shown at most this wide, and
/// no less than about 320 px wide (a phone's column), where its text must
/// still read at 11 px or more.
const BLOCK_WIDTH: f64 = 380.0;
/// Font size of the text in the blocks \[px\].
const BLOCK_FONT: f64 = 14.0;
/// Font size of the signals' labels beside the arrows \[px\].
const LABEL_FONT: f64 = 13.5;

/// The AFLSC loop (paper Fig. 5) as an SVG block diagram: the blocks in one
/// column, signal flowing down, the two feedbacks (the estimates `â` and
/// the measured `p_L, ẋ_p`) going back up on the right. A column rather
/// than the paper's rows keeps it narrow: at a phone's width its text is
/// as large as the page's small print.
pub fn aflsc_block_svg() -> String {
    // Top to bottom: reference, control law, valve command, plant,
    // sensors, error, adaptation.
    let blocks: [&[&str]; 7] = [
        &["reference x_d, ẋ_d, ẍ_d"],
        &["ν = â₁(ẍ_d − k_v ė − k_p e)", "+ â₂ ẋ_p + â₃   (Eq. 28)"],
        &["u = √2 A_p (ν − λ p_L) / (K_v r),", "r = √(p_S − p_T − sign(u) p_L),", "|u| ≤ 1   (Eq. 33)"],
        &["servo valve, cylinder, arm"],
        &["sensors: noise, quantisation,", "filters, ẋ by differentiation"],
        &["e = x_p − x_d, ė", "from the measured signals"],
        &["adaptation (Eq. 32)", "â = â(0) − γ∫e w dt − α e w", "w = [ẍ_d − k_v ė − k_p e, ẋ_p, 1]"],
    ];
    // Labels of the arrows down from each block to the next.
    let down = ["", "ν", "u", "x_p, p_A, p_B", "measured", "e, ė"];
    let (x, w, line, gap) = (8.0, 268.0, 18.0, 34.0);
    let mut tops = Vec::new();
    let mut y = 8.0;
    for b in &blocks {
        let h = b.len() as f64 * line + 14.0;
        tops.push((y, h));
        y += h + gap;
    }
    let height = y - gap + 8.0;
    let mid = |k: usize| tops[k].0 + tops[k].1 / 2.0;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {BLOCK_WIDTH} {height}" width="{BLOCK_WIDTH}" height="{height}" font-family="DejaVu Sans, sans-serif" font-size="{BLOCK_FONT}" role="img" aria-label="Block diagram of the AFLSC loop">
<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0 0 L10 5 L0 10 z"/></marker></defs>
<rect width="100%" height="100%" fill="#fff"/>"##
    );
    for (b, (top, h)) in blocks.iter().zip(&tops) {
        let _ = writeln!(
            svg,
            r##"<rect x="{x}" y="{top}" width="{w}" height="{h}" rx="6" fill="#f4f8fb" stroke="#0072b2" stroke-width="2"/>"##
        );
        // Baselines centred in the block: a line's text sits about 0.35 em below its middle.
        let first = top + h / 2.0 - line * (b.len() as f64 - 1.0) / 2.0 + 0.35 * BLOCK_FONT;
        for (k, l) in b.iter().enumerate() {
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                x + w / 2.0,
                first + line * k as f64,
                crate::format::esc(l)
            );
        }
    }
    let arrow = |svg: &mut String, d: String| {
        let _ =
            writeln!(svg, r##"<path d="{d}" stroke="#000" stroke-width="1.6" fill="none" marker-end="url(#arrow)"/>"##);
    };
    let label = |svg: &mut String, x: f64, y: f64, anchor: &str, s: &str| {
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{LABEL_FONT}" text-anchor="{anchor}">{}</text>"#,
            crate::format::esc(s)
        );
    };
    let cx = x + w / 2.0;
    for (k, s) in down.iter().enumerate() {
        let (from, to) = (tops[k].0 + tops[k].1, tops[k + 1].0);
        arrow(&mut svg, format!("M{cx} {from} V{to}"));
        if !s.is_empty() {
            label(&mut svg, cx + 8.0, (from + to) / 2.0 + 0.35 * LABEL_FONT, "start", s);
        }
    }
    // Feedbacks on the right: the error block's measured signals to the
    // valve command (inner), the estimates to the control law (outer).
    let right = x + w;
    let (inner, outer) = (right + 22.0, BLOCK_WIDTH - 10.0);
    arrow(&mut svg, format!("M{right} {} H{inner} V{} H{right}", mid(5), mid(2)));
    label(&mut svg, inner + 6.0, (mid(3) + mid(4)) / 2.0 + 0.35 * LABEL_FONT, "start", "p_L, ẋ_p");
    arrow(&mut svg, format!("M{right} {} H{outer} V{} H{right}", mid(6), mid(1)));
    label(&mut svg, outer - 6.0, (mid(1) + mid(2)) / 2.0 + 0.35 * LABEL_FONT, "end", "â");
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydroservo::plant::Plant;
    use hydroservo::reference;

    #[test]
    fn pins_sit_at_the_mount_distance() {
        let robot = reference::robot();
        let x = [0.1, 0.05];
        let p = pose(&robot.mechanism, x);
        for (i, (inner, outer)) in p.pins.iter().enumerate() {
            let l = ((outer.0 - inner.0).powi(2) + (outer.1 - inner.1).powi(2)).sqrt();
            let expected = robot.mechanism.mounts[i].params.l_min + x[i];
            assert!((l - expected).abs() < 1e-9, "cylinder {i}: pin distance {l} against L_min + x_p {expected}");
        }
        let svg = robot_svg(&robot.mechanism, robot.strokes());
        assert!(svg.starts_with("<svg") && svg.contains("HSS 2") && svg.contains("0.1 m"));
        let block = aflsc_block_svg();
        assert!(block.contains("Eq. 32") && block.contains("marker-end"));
    }

    /// The page shows the diagram in half its width on a desktop (about
    /// 500 px) and in a phone's column (about 320 px of a 360 px screen),
    /// never wider than the SVG's own width: text of `font-size` f is shown
    /// f × min(1, shown width / SVG width) px high.
    #[test]
    fn block_diagram_text_reads_on_a_phone_and_a_desktop() {
        let svg = aflsc_block_svg();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let root = doc.root_element();
        let width: f64 = root.attribute("width").unwrap().parse().unwrap();
        let base: f64 = root.attribute("font-size").unwrap().parse().unwrap();
        let texts: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("text")).collect();
        assert!(texts.len() > 15, "{} texts", texts.len());
        for shown in [320.0, 500.0, 1000.0] {
            let scale = f64::min(1.0, shown / width);
            for t in &texts {
                let size = t.attribute("font-size").map_or(base, |s| s.parse().unwrap());
                assert!(size * scale >= 11.0, "{:?} is {:.1} px at {shown} px", t.text(), size * scale);
            }
        }
    }

    /// Laid out with the font the report names, each text of the diagram
    /// lies inside one block or clear of all of them, within the drawing.
    #[test]
    fn block_diagram_text_fits_its_blocks() {
        let svg = aflsc_block_svg();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let num = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f32>().unwrap();
        let blocks: Vec<[f32; 4]> = doc
            .descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("x").is_some())
            .map(|n| [num(&n, "x"), num(&n, "y"), num(&n, "x") + num(&n, "width"), num(&n, "y") + num(&n, "height")])
            .collect();
        assert_eq!(blocks.len(), 7);
        let tree = crate::plot::raster::parse(&svg).unwrap();
        let (w, h) = (tree.size().width(), tree.size().height());
        let mut texts = Vec::new();
        fn collect(g: &resvg::usvg::Group, out: &mut Vec<resvg::usvg::Rect>) {
            for n in g.children() {
                match n {
                    resvg::usvg::Node::Group(g) => collect(g, out),
                    resvg::usvg::Node::Text(t) => out.push(t.abs_bounding_box()),
                    _ => {}
                }
            }
        }
        collect(tree.root(), &mut texts);
        assert!(texts.len() > 15, "{} texts laid out", texts.len());
        for t in &texts {
            let (l, top, r, b) = (t.left(), t.top(), t.right(), t.bottom());
            assert!(l >= 0.0 && top >= 0.0 && r <= w && b <= h, "{t:?} outside {w}×{h}");
            let inside =
                blocks.iter().filter(|k| l >= k[0] + 3.0 && r <= k[2] - 3.0 && top >= k[1] && b <= k[3]).count();
            let touching = blocks.iter().filter(|k| l < k[2] && r > k[0] && top < k[3] && b > k[1]).count();
            assert!(inside == 1 || touching == 0, "{t:?}: inside {inside} blocks, touching {touching}");
        }
    }
}
