//! Drawing a [`Figure`] as SVG.

use std::fmt::Write;

use crate::chart::{Axis, Bars, Figure, Panel, Stick, Style, XyPanel};
use crate::{PALETTE, font, ticks};

const FONT: f64 = 13.0;
const SMALL: f64 = 11.0;
const LEFT: f64 = 74.0;
const RIGHT: f64 = 18.0;
const TOP: f64 = 30.0;
const BOTTOM: f64 = 44.0;
const FIGURE_TITLE: f64 = 34.0;

/// XML text escaping.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// A rectangle of the figure in px.
#[derive(Clone, Copy)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

/// The SVG of `fig`; its element ids start with `ids` (unique per figure
/// when several share one page).
pub fn svg(fig: &Figure, ids: &str) -> String {
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols);
    let height_of = |r: usize| {
        *fig.row_heights
            .get(r)
            .or(fig.row_heights.last())
            .unwrap_or(&300.0)
    };
    let width = fig.cell_width * cols as f64;
    let height = FIGURE_TITLE + (0..rows).map(height_of).sum::<f64>();
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" role="img"><title>{}</title><style>{}</style><rect width="100%" height="100%" fill="white"/>"#,
        esc(&fig.title),
        font::style()
    );
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="22" font-size="16" text-anchor="middle" fill="#222">{}</text>"##,
        width / 2.0,
        esc(&fig.title)
    );
    let mut y = FIGURE_TITLE;
    for r in 0..rows {
        let h = height_of(r);
        for c in 0..cols {
            let Some(panel) = fig.panels.get(r * cols + c) else {
                break;
            };
            let cell = Rect {
                x: c as f64 * fig.cell_width,
                y,
                w: fig.cell_width,
                h,
            };
            match panel {
                Panel::Xy(p) => xy(&mut s, p, cell, ids),
                Panel::Stick(p) => stick(&mut s, p, cell),
                Panel::Bars(p) => bars(&mut s, p, cell),
            }
        }
        y += h;
    }
    s.push_str("</svg>\n");
    s
}

fn plot_area(cell: Rect) -> Rect {
    Rect {
        x: cell.x + LEFT,
        y: cell.y + TOP,
        w: (cell.w - LEFT - RIGHT).max(10.0),
        h: (cell.h - TOP - BOTTOM).max(10.0),
    }
}

fn title(s: &mut String, text: &str, cell: Rect) {
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="{FONT}" text-anchor="middle" fill="#222">{}</text>"##,
        cell.x + LEFT + (cell.w - LEFT - RIGHT) / 2.0,
        cell.y + TOP - 10.0,
        esc(text)
    );
}

/// The data range of an axis: fixed, or fitted (positive values only on a log axis).
fn range(axis: &Axis, values: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some(r) = axis.range {
        return r;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!axis.log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if axis.log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if axis.log {
        if hi <= lo * 1.0001 {
            return (lo / 2.0, hi * 2.0);
        }
        let pad = (hi / lo).powf(0.04);
        (lo / pad, hi * pad)
    } else {
        if hi - lo <= 1e-12 * hi.abs().max(1e-300) {
            let d = if hi == 0.0 { 1.0 } else { 0.1 * hi.abs() };
            return (lo - d, hi + d);
        }
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

/// data → px along an axis.
struct Map {
    lo: f64,
    hi: f64,
    log: bool,
    a: f64,
    b: f64,
}

impl Map {
    fn new(axis: &Axis, (lo, hi): (f64, f64), a: f64, b: f64) -> Map {
        Map {
            lo,
            hi,
            log: axis.log,
            a,
            b,
        }
    }
    fn at(&self, v: f64) -> f64 {
        let t = if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        self.a + t * (self.b - self.a)
    }
    fn ticks(&self) -> Vec<f64> {
        if self.log {
            ticks::log(self.lo, self.hi)
        } else if (self.lo, self.hi) == (-180.0, 180.0) {
            // Phase in degrees: quarter turns.
            vec![-180.0, -90.0, 0.0, 90.0, 180.0]
        } else {
            ticks::linear(self.lo, self.hi, 5)
        }
    }
}

/// A horizontal grid line at each of `ym`'s ticks across `area`.
fn grid_rows(s: &mut String, ym: &Map, area: Rect) {
    for t in ym.ticks() {
        let py = ym.at(t);
        let _ = write!(
            s,
            r#"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}"/>"#,
            area.x,
            area.x + area.w
        );
    }
}

fn axes(s: &mut String, area: Rect, xm: &Map, ym: &Map, x: &Axis, y: &Axis) {
    let _ = write!(s, r##"<g stroke="#e3e3e3" stroke-width="1">"##);
    for t in xm.ticks() {
        let px = xm.at(t);
        let _ = write!(
            s,
            r#"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}"/>"#,
            area.y,
            area.y + area.h
        );
    }
    grid_rows(s, ym, area);
    s.push_str("</g>");
    let _ = write!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#555"/>"##,
        area.x, area.y, area.w, area.h
    );
    for t in xm.ticks() {
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="{SMALL}" text-anchor="middle" fill="#333">{}</text>"##,
            xm.at(t),
            area.y + area.h + 15.0,
            esc(&ticks::label(t))
        );
    }
    for t in ym.ticks() {
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="{SMALL}" text-anchor="end" fill="#333">{}</text>"##,
            area.x - 6.0,
            ym.at(t) + 4.0,
            esc(&ticks::label(t))
        );
    }
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="{FONT}" text-anchor="middle" fill="#222">{}</text>"##,
        area.x + area.w / 2.0,
        area.y + area.h + 34.0,
        esc(&x.label)
    );
    let (lx, ly) = (area.x - 56.0, area.y + area.h / 2.0);
    let _ = write!(
        s,
        r##"<text x="{lx:.1}" y="{ly:.1}" font-size="{FONT}" text-anchor="middle" fill="#222" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"##,
        esc(&y.label)
    );
}

fn xy(s: &mut String, p: &XyPanel, cell: Rect, ids: &str) {
    title(s, &p.title, cell);
    let area = plot_area(cell);
    let xs = range(
        &p.x,
        p.series.iter().flat_map(|q| q.points.iter().map(|pt| pt.0)),
    );
    let ys = range(
        &p.y,
        p.series.iter().flat_map(|q| q.points.iter().map(|pt| pt.1)),
    );
    let xm = Map::new(&p.x, xs, area.x, area.x + area.w);
    let ym = Map::new(&p.y, ys, area.y + area.h, area.y);
    axes(s, area, &xm, &ym, &p.x, &p.y);
    let clip = format!("{ids}c{}", s.len());
    let _ = write!(
        s,
        r#"<clipPath id="{clip}"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath><g clip-path="url(#{clip})">"#,
        area.x, area.y, area.w, area.h
    );
    for m in &p.markers {
        if m.x.is_finite() && m.x >= xs.0 && m.x <= xs.1 {
            let px = xm.at(m.x);
            let _ = write!(
                s,
                r#"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="{}" stroke-opacity="0.55" stroke-dasharray="2 3" stroke-width="1"/><text x="{:.1}" y="{:.1}" font-size="10" fill="{}">{}</text>"#,
                area.y,
                area.y + area.h,
                colour(m.colour),
                px + 2.0,
                area.y + 11.0,
                colour(m.colour),
                esc(&m.label)
            );
        }
    }
    let inside = |x: f64, y: f64| {
        x.is_finite() && y.is_finite() && (!p.x.log || x > 0.0) && (!p.y.log || y > 0.0)
    };
    for q in &p.series {
        let c = colour(q.colour);
        match q.style {
            Style::Points => {
                for &(x, y) in q.points.iter().filter(|(x, y)| inside(*x, *y)) {
                    let _ = write!(
                        s,
                        r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="none" stroke="{c}" stroke-width="1.5"/>"#,
                        xm.at(x),
                        ym.at(y)
                    );
                }
            }
            Style::Line | Style::Dashed => {
                let mut d = String::new();
                let mut pen = false;
                for &(x, y) in &q.points {
                    if inside(x, y) {
                        let _ = write!(
                            d,
                            "{}{:.2},{:.2}",
                            if pen { " L" } else { " M" },
                            xm.at(x),
                            ym.at(y)
                        );
                        pen = true;
                    } else {
                        pen = false;
                    }
                }
                let dash = if q.style == Style::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                let _ = write!(
                    s,
                    r#"<path d="{}" fill="none" stroke="{c}" stroke-width="1.8"{dash}/>"#,
                    d.trim()
                );
            }
        }
    }
    s.push_str("</g>");
    legend(s, p, area);
}

fn legend(s: &mut String, p: &XyPanel, area: Rect) {
    let items: Vec<_> = p.series.iter().filter(|q| !q.label.is_empty()).collect();
    if items.is_empty() {
        return;
    }
    let w = items
        .iter()
        .map(|q| font::width(&q.label, SMALL))
        .fold(0.0, f64::max)
        + 40.0;
    let h = 16.0 * items.len() as f64 + 6.0;
    let (x0, y0) = (area.x + area.w - w - 6.0, area.y + 6.0);
    let _ = write!(
        s,
        r##"<rect x="{x0:.1}" y="{y0:.1}" width="{w:.1}" height="{h:.1}" fill="white" fill-opacity="0.85" stroke="#bbb"/>"##
    );
    for (i, q) in items.iter().enumerate() {
        let y = y0 + 14.0 + 16.0 * i as f64;
        let c = colour(q.colour);
        match q.style {
            Style::Points => {
                let _ = write!(
                    s,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="none" stroke="{c}" stroke-width="1.5"/>"#,
                    x0 + 16.0,
                    y - 4.0
                );
            }
            st => {
                let dash = if st == Style::Dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                let _ = write!(
                    s,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="1.8"{dash}/>"#,
                    x0 + 6.0,
                    y - 4.0,
                    x0 + 28.0,
                    y - 4.0
                );
            }
        }
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{y:.1}" font-size="{SMALL}" fill="#222">{}</text>"##,
            x0 + 34.0,
            esc(&q.label)
        );
    }
}

fn stick(s: &mut String, p: &Stick, cell: Rect) {
    title(s, &p.title, cell);
    let area = Rect {
        x: cell.x + 12.0,
        y: cell.y + TOP,
        w: cell.w - 24.0,
        h: cell.h - TOP - 12.0,
    };
    let pts = p
        .rest
        .iter()
        .chain(&p.moved)
        .flat_map(|(a, b)| [*a, *b])
        .chain(p.centres.iter().copied());
    let (mut x0, mut x1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for [x, z] in pts.filter(|q| q[0].is_finite() && q[1].is_finite()) {
        (x0, x1, z0, z1) = (x0.min(x), x1.max(x), z0.min(z), z1.max(z));
    }
    if !x0.is_finite() {
        return;
    }
    // Equal scales, with a margin.
    let span = (x1 - x0).max(z1 - z0).max(1e-6) * 1.15;
    let scale = (area.w / span).min(area.h / span);
    let (cx, cz) = ((x0 + x1) / 2.0, (z0 + z1) / 2.0);
    let at = |q: [f64; 2]| {
        (
            area.x + area.w / 2.0 + (q[0] - cx) * scale,
            area.y + area.h / 2.0 - (q[1] - cz) * scale,
        )
    };
    let line = |s: &mut String, (a, b): &([f64; 2], [f64; 2]), stroke: &str, w: f64| {
        let ((ax, ay), (bx, by)) = (at(*a), at(*b));
        let _ = write!(
            s,
            r#"<line x1="{ax:.1}" y1="{ay:.1}" x2="{bx:.1}" y2="{by:.1}" stroke="{stroke}" stroke-width="{w}" stroke-linecap="round"/>"#
        );
    };
    for seg in &p.rest {
        line(s, seg, "#bbbbbb", 3.0);
    }
    if p.animate {
        // rest → displaced → rest → opposite → rest, linearly in between.
        for ((a, b), (ra, rb)) in p.moved.iter().zip(&p.rest) {
            let ((ax, ay), (bx, by)) = (at(*a), at(*b));
            let ((rax, ray), (rbx, rby)) = (at(*ra), at(*rb));
            let sw = |m: f64, r: f64| format!("{r:.1};{m:.1};{r:.1};{:.1};{r:.1}", 2.0 * r - m);
            let _ = write!(
                s,
                r#"<line stroke="{}" stroke-width="3" stroke-linecap="round" x1="{rax:.1}" y1="{ray:.1}" x2="{rbx:.1}" y2="{rby:.1}"><animate attributeName="x1" values="{}" dur="1s" repeatCount="indefinite"/><animate attributeName="y1" values="{}" dur="1s" repeatCount="indefinite"/><animate attributeName="x2" values="{}" dur="1s" repeatCount="indefinite"/><animate attributeName="y2" values="{}" dur="1s" repeatCount="indefinite"/></line>"#,
                colour(0),
                sw(ax, rax),
                sw(ay, ray),
                sw(bx, rbx),
                sw(by, rby)
            );
        }
    } else {
        for seg in &p.moved {
            line(s, seg, colour(0), 3.0);
        }
        for c in &p.centres {
            let (x, y) = at(*c);
            let _ = write!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{}"/>"#,
                colour(1)
            );
        }
    }
}

fn bars(s: &mut String, p: &Bars, cell: Rect) {
    title(s, &p.title, cell);
    let area = Rect {
        x: cell.x + LEFT,
        y: cell.y + TOP,
        w: cell.w - LEFT - RIGHT,
        h: cell.h - TOP - BOTTOM - 10.0,
    };
    let axis = Axis::linear(&p.y_label);
    let (lo, hi) = range(&axis, p.values.iter().copied().chain([0.0]));
    let ym = Map::new(&axis, (lo, hi), area.y + area.h, area.y);
    let _ = write!(s, r##"<g stroke="#e3e3e3">"##);
    grid_rows(s, &ym, area);
    s.push_str("</g>");
    for t in ym.ticks() {
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="{SMALL}" text-anchor="end" fill="#333">{}</text>"##,
            area.x - 6.0,
            ym.at(t) + 4.0,
            esc(&ticks::label(t))
        );
    }
    let n = p.values.len().max(1) as f64;
    let slot = area.w / n;
    let zero = ym.at(0.0);
    for (i, (v, l)) in p.values.iter().zip(&p.labels).enumerate() {
        let x = area.x + slot * (i as f64 + 0.15);
        let y = ym.at(*v);
        let (top, h) = if y < zero {
            (y, zero - y)
        } else {
            (zero, y - zero)
        };
        if p.animate {
            // The bar swings between +value and −value about the zero line.
            let (up, down) = (
                format!("{top:.1}"),
                format!("{:.1}", if y < zero { zero } else { zero - h }),
            );
            let _ = write!(
                s,
                r#"<rect x="{x:.1}" y="{top:.1}" width="{:.1}" height="{h:.1}" fill="{}"><animate attributeName="y" values="{up};{zero:.1};{down};{zero:.1};{up}" dur="1s" repeatCount="indefinite"/><animate attributeName="height" values="{h:.1};0;{h:.1};0;{h:.1}" dur="1s" repeatCount="indefinite"/></rect>"#,
                slot * 0.7,
                colour(0)
            );
        } else {
            let _ = write!(
                s,
                r#"<rect x="{x:.1}" y="{top:.1}" width="{:.1}" height="{h:.1}" fill="{}"/>"#,
                slot * 0.7,
                colour(if *v < 0.0 { 1 } else { 0 })
            );
        }
        let (lx, ly) = (area.x + slot * (i as f64 + 0.5), area.y + area.h + 12.0);
        let _ = write!(
            s,
            r##"<text x="{lx:.1}" y="{ly:.1}" font-size="10" text-anchor="end" fill="#333" transform="rotate(-35 {lx:.1} {ly:.1})">{}</text>"##,
            esc(l)
        );
    }
    let _ = write!(
        s,
        r##"<line x1="{:.1}" y1="{zero:.1}" x2="{:.1}" y2="{zero:.1}" stroke="#555"/>"##,
        area.x,
        area.x + area.w
    );
    let (lx, ly) = (area.x - 56.0, area.y + area.h / 2.0);
    let _ = write!(
        s,
        r##"<text x="{lx:.1}" y="{ly:.1}" font-size="{FONT}" text-anchor="middle" fill="#222" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"##,
        esc(&p.y_label)
    );
}
