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
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.0} {h:.0}" width="{w:.0}" height="{h:.0}" font-family="sans-serif" font-size="15" role="img" aria-label="The reference robot to scale">"#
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

/// The AFLSC loop (paper Fig. 5) as an SVG block diagram.
pub fn aflsc_block_svg() -> String {
    // (x, y, w, h, lines of text)
    let boxes: [(f64, f64, f64, f64, &[&str]); 7] = [
        (10.0, 40.0, 140.0, 70.0, &["reference", "x_d, ẋ_d, ẍ_d"]),
        (230.0, 40.0, 230.0, 70.0, &["ν = â₁(ẍ_d − k_v ė − k_p e)", "+ â₂ ẋ_p + â₃  (Eq. 28)"]),
        (
            540.0,
            40.0,
            250.0,
            70.0,
            &["u = √2 A_p (ν − λ p_L) /", "(K_v √(p_S − p_T − sign(u) p_L))", "(Eq. 33), |u| ≤ 1"],
        ),
        (870.0, 40.0, 170.0, 70.0, &["servo valve,", "cylinder, arm"]),
        (870.0, 190.0, 170.0, 80.0, &["sensors: noise,", "quantisation, filters,", "ẋ from differentiation"]),
        (
            230.0,
            190.0,
            230.0,
            80.0,
            &["adaptation (Eq. 32)", "â = â(0) − γ∫e w dt − α e w", "w = [ẍ_d − k_v ė − k_p e, ẋ_p, 1]"],
        ),
        (540.0, 190.0, 250.0, 80.0, &["e = x_p − x_d, ė", "from the measured signals"]),
    ];
    let mut svg = String::from(
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1050 290" width="1050" height="290" font-family="sans-serif" font-size="13" role="img" aria-label="Block diagram of the AFLSC loop">
<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0 0 L10 5 L0 10 z"/></marker></defs>
<rect width="100%" height="100%" fill="#fff"/>
"##,
    );
    for (x, y, w, h, lines) in boxes {
        let _ = writeln!(
            svg,
            r##"<rect x="{x}" y="{y}" width="{w}" height="{h}" rx="6" fill="#f4f8fb" stroke="#0072b2" stroke-width="2"/>"##
        );
        let top = y + h / 2.0 - 8.0 * (lines.len() as f64 - 1.0) + 4.0;
        for (k, l) in lines.iter().enumerate() {
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                x + w / 2.0,
                top + 16.0 * k as f64,
                crate::format::esc(l)
            );
        }
    }
    // (path, label, label position): labels sit beside their arrows, clear of the boxes.
    let arrows: [(&str, &str, (f64, f64)); 8] = [
        ("M150 75 H230", "", (0.0, 0.0)),
        ("M460 75 H540", "ν", (496.0, 68.0)),
        ("M790 75 H870", "u", (826.0, 68.0)),
        ("M955 110 V190", "x_p, p_A, p_B", (962.0, 155.0)),
        ("M870 230 H790", "measured", (801.0, 222.0)),
        ("M540 230 H460", "e, ė", (486.0, 222.0)),
        ("M345 190 V110", "â", (352.0, 155.0)),
        ("M665 190 V110", "p_L, ẋ_p", (672.0, 155.0)),
    ];
    for (d, label, (x, y)) in arrows {
        let _ =
            writeln!(svg, r##"<path d="{d}" stroke="#000" stroke-width="1.6" fill="none" marker-end="url(#arrow)"/>"##);
        if !label.is_empty() {
            let _ = writeln!(svg, r#"<text x="{x}" y="{y}" font-size="12">{}</text>"#, crate::format::esc(label));
        }
    }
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
}
