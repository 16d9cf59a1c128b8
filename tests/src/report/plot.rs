//! `docs/speed-vs-error.svg`: M0 instructions per pixel against the share
//! of pixels that are not exactly the reference's, both on log scales, one
//! labelled point per variant, and the Pareto front.
//!
//! plotters' SVG backend writes text as `<text>` elements and sizes it with
//! its built-in estimate, so no system font is needed to draw it.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::report::pareto_front;

/// One point of the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// The label next to it.
    pub label: String,
    /// Instructions per pixel on M0.
    pub instructions_per_px: f64,
    /// Exactly equal pixels, in percent.
    pub exact_percent: f64,
}

const WIDTH: u32 = 900;
const HEIGHT: u32 = 600;
const FONT: &str = "sans-serif";
const LABEL_SIZE: u32 = 14;
const POINT: RGBColor = RGBColor(0x1f, 0x5f, 0xa8);
const FRONT: RGBColor = RGBColor(0xd0, 0x45, 0x1b);
const GREY: RGBColor = RGBColor(90, 90, 90);

/// Tick values that cover `lo..=hi` (> 0), from the largest one at or
/// below `lo` to the smallest one at or above `hi`: 1, 2, 5 per decade, or
/// 1, 1.5, 2, 3, … 8 when the range spans less than 30×.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let steps: &[f64] = if hi / lo < 30.0 {
        &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut values = Vec::new();
    let mut decade = 10f64.powf(lo.log10().floor());
    let below = |v: f64| v <= lo * (1.0 + 1e-9);
    loop {
        for step in steps {
            let value = step * decade;
            if below(value) {
                values.clear();
            }
            values.push(value);
            if value >= hi * (1.0 - 1e-9) {
                return values;
            }
        }
        decade *= 10.0;
    }
}

/// `value` with as many decimals as its size needs (0.005 → "0.005",
/// 20000 → "20000").
fn tick_label(value: f64) -> String {
    let decimals = (-value.log10().floor()).max(0.0) as usize;
    format!("{value:.decimals$}")
}

/// The y value of a point: the share of pixels not exactly equal, in
/// percent, with all-exact drawn at `floor`.
fn inexact(point: &Point, floor: f64) -> f64 {
    (100.0 - point.exact_percent).max(floor)
}

/// Draws `points` into the SVG at `path`; `subtitle` goes under the title.
pub fn draw(points: &[Point], subtitle: &str, path: &Path) -> Result<(), String> {
    let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    draw_on(&root, points, subtitle).map_err(|err| format!("{}: {err}", path.display()))?;
    root.present()
        .map_err(|err| format!("{}: {err}", path.display()))
}

/// A label's estimated box in pixels: (left, top, right, bottom).
type Box2 = (i32, i32, i32, i32);

fn overlaps(a: Box2, b: Box2) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Small boxes every few pixels along the polyline `points`, so that
/// labels keep off it.
fn along(points: &[(i32, i32)]) -> Vec<Box2> {
    let mut boxes = Vec::new();
    for pair in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let length = f64::from((x1 - x0).pow(2) + (y1 - y0).pow(2)).sqrt();
        let steps = (length / 4.0).ceil().max(1.0) as i32;
        for i in 0..=steps {
            let x = x0 + (x1 - x0) * i / steps;
            let y = y0 + (y1 - y0) * i / steps;
            boxes.push((x - 2, y - 2, x + 2, y + 2));
        }
    }
    boxes
}

/// The estimated width in pixels of a two-line label.
fn label_width(name: &str, figure: &str) -> i32 {
    let chars = name.chars().count().max(figure.chars().count()) as i32;
    chars * LABEL_SIZE as i32 * 11 / 20
}

/// Places each two-line label (`lines`: its name, then its figure) next to
/// its point (pixel coordinates `at`) where its box overlaps no other
/// label, point or obstacle, is nearer its own point than any other, and
/// stays inside `area`, trying right, left,
/// above and below in turn; returns each label's top-left offset from its
/// point.
fn place_labels(
    at: &[(i32, i32)],
    lines: &[(String, String)],
    obstacles: &[Box2],
    area: Box2,
) -> Vec<(i32, i32)> {
    let size = LABEL_SIZE as i32;
    let height = 2 * size + 2;
    let width_of = |(name, figure): &(String, String)| label_width(name, figure);
    // Right, left, above, below; then the same one and two label heights
    // further out.
    let candidates = |w: i32| {
        let mut offsets = Vec::new();
        for ring in 0..3 {
            let out = ring * (height + 4);
            offsets.extend([
                (14, -height / 2 - out),
                (14, -height / 2 + out),
                (14, -height - 4 - out),
                (14, 4 + out),
                (-w - 14, -height / 2 - out),
                (-w - 14, -height / 2 + out),
                (-w - 14, -height - 4 - out),
                (-w - 14, 4 + out),
                (-w / 2, -height - 12 - out),
                (-w / 2, 12 + out),
            ]);
        }
        offsets
    };
    let dot = |(x, y): (i32, i32)| (x - 10, y - 10, x + 10, y + 10);
    let mut placed: Vec<Box2> = at.iter().map(|&p| dot(p)).collect();
    placed.extend_from_slice(obstacles);
    let mut offsets = Vec::new();
    for (&(x, y), label) in at.iter().zip(lines) {
        let w = width_of(label);
        let box_at = |(dx, dy): (i32, i32)| (x + dx, y + dy, x + dx + w, y + dy + height);
        let inside = |b: Box2| b.0 >= area.0 && b.1 >= area.1 && b.2 <= area.2 && b.3 <= area.3;
        // The first free place, else the one with the fewest overlaps; a
        // place nearer another point than its own counts as a clash (the
        // label would read as that point's).
        let gap = |b: Box2, (px, py): (i32, i32)| {
            let dx = (b.0 - px).max(px - b.2).max(0);
            let dy = (b.1 - py).max(py - b.3).max(0);
            dx * dx + dy * dy
        };
        let clashes = |b: Box2| {
            let outside = usize::from(!inside(b)) * 1000;
            let own = gap(b, (x, y));
            let misleading = at
                .iter()
                .filter(|&&p| p != (x, y) && gap(b, p) <= own)
                .count();
            outside + misleading * 10 + placed.iter().filter(|&&p| overlaps(p, b)).count()
        };
        let options = candidates(w);
        let offset = options
            .iter()
            .copied()
            .find(|&offset| clashes(box_at(offset)) == 0)
            .or_else(|| options.iter().copied().min_by_key(|&o| clashes(box_at(o))))
            .unwrap_or((14, -height / 2));
        placed.push(box_at(offset));
        offsets.push(offset);
    }
    offsets
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[Point],
    subtitle: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (header, plot_area) = root.split_vertically(92);
    header.draw(&Text::new(
        "fixray: instructions per pixel on Cortex-M0 vs pixels not exact",
        (20, 10),
        (FONT, 22).into_font().color(&BLACK),
    ))?;
    header.draw(&Text::new(
        subtitle.to_owned(),
        (20, 40),
        (FONT, 13).into_font().color(&GREY),
    ))?;
    // The legend, in the header so that it never hides a point.
    let legend = (FONT, 13).into_font().color(&BLACK);
    header.draw(&Circle::new((32, 72), 5, POINT.filled()))?;
    header.draw(&Text::new(
        "a variant (name, and its share of exactly equal pixels)",
        (46, 64),
        legend.clone(),
    ))?;
    header.draw(&PathElement::new(
        vec![(420, 72), (446, 72)],
        FRONT.stroke_width(2),
    ))?;
    header.draw(&Circle::new((433, 72), 8, FRONT.stroke_width(2)))?;
    header.draw(&Text::new(
        "Pareto front: no other variant is both cheaper and more exact",
        (456, 64),
        legend,
    ))?;

    let xs: Vec<f64> = points.iter().map(|p| p.instructions_per_px).collect();
    let x_ticks = if xs.is_empty() {
        vec![1000.0, 2000.0, 5000.0, 10000.0, 20000.0]
    } else {
        let lo = xs.iter().copied().fold(f64::MAX, f64::min);
        let hi = xs.iter().copied().fold(0.0, f64::max);
        log_ticks(lo * 0.85, hi * 1.3)
    };
    let nonzero = points
        .iter()
        .map(|p| 100.0 - p.exact_percent)
        .filter(|&v| v > 0.0);
    let y_min = nonzero.clone().fold(f64::MAX, f64::min).min(1.0);
    let y_max = nonzero.fold(0.0, f64::max).max(y_min * 10.0);
    let y_ticks = log_ticks(y_min * 0.5, y_max * 2.5);
    let floor = y_ticks[0];
    let (x_lo, x_hi) = (x_ticks[0], x_ticks[x_ticks.len() - 1]);
    let (y_lo, y_hi) = (y_ticks[0], y_ticks[y_ticks.len() - 1]);
    // Light grid lines at every whole step of each decade (6000, 7000, …).
    let light = |ticks: &[f64], lo: f64, hi: f64| -> Vec<f64> {
        let mut decade = 10f64.powf(lo.log10().floor());
        let mut lines = Vec::new();
        while decade < hi {
            for step in 1..10 {
                let value = f64::from(step) * decade;
                if value > lo && value < hi && !ticks.iter().any(|t| (t - value).abs() < 1e-9 * t) {
                    lines.push(value);
                }
            }
            decade *= 10.0;
        }
        lines
    };

    let mut chart = ChartBuilder::on(&plot_area)
        .margin_left(20)
        .margin_right(40)
        .margin_bottom(16)
        .x_label_area_size(56)
        .y_label_area_size(80)
        .build_cartesian_2d(
            (x_lo..x_hi)
                .log_scale()
                .with_key_points(x_ticks.clone())
                .with_light_points(light(&x_ticks, x_lo, x_hi)),
            (y_lo..y_hi)
                .log_scale()
                .with_key_points(y_ticks.clone())
                .with_light_points(light(&y_ticks, y_lo, y_hi)),
        )?;
    chart
        .configure_mesh()
        .x_desc("instructions per pixel on Cortex-M0 (QEMU count, log scale; fewer is better)")
        .y_desc("pixels not exactly the reference's (%, Rgb565, log scale; fewer is better)")
        .axis_desc_style((FONT, 15))
        .label_style((FONT, 13))
        .x_label_formatter(&|&x| tick_label(x))
        .y_label_formatter(&|&y| tick_label(y))
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;

    let coords: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.instructions_per_px, inexact(p, floor)))
        .collect();
    let quality: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.instructions_per_px, p.exact_percent))
        .collect();
    let front: Vec<(f64, f64)> = pareto_front(&quality)
        .into_iter()
        .map(|i| coords[i])
        .collect();
    chart.draw_series(LineSeries::new(front.clone(), FRONT.stroke_width(2)))?;
    chart.draw_series(
        front
            .iter()
            .map(|&at| Circle::new(at, 9, FRONT.stroke_width(2))),
    )?;

    let labels: Vec<(String, String)> = points
        .iter()
        .map(|p| {
            let figure = if p.exact_percent >= 100.0 {
                "all exact".to_owned()
            } else {
                format!("{:.3} % exact", p.exact_percent)
            };
            (p.label.clone(), figure)
        })
        .collect();
    let pixels: Vec<(i32, i32)> = coords.iter().map(|c| chart.backend_coord(c)).collect();
    let (x_px, y_px) = chart.plotting_area().get_pixel_range();
    // Labels may reach into the right margin, so that a point at the
    // right edge can have its label above it instead of beside another.
    let right = (root.dim_in_pixel().0 as i32 - 4).max(x_px.end);
    let area = (x_px.start, y_px.start, right, y_px.end);
    let front_px: Vec<(i32, i32)> = front.iter().map(|c| chart.backend_coord(c)).collect();
    let offsets = place_labels(&pixels, &labels, &along(&front_px), area);
    let name_style = (FONT, LABEL_SIZE).into_font().color(&BLACK);
    let figure_style = (FONT, LABEL_SIZE - 1).into_font().color(&GREY);
    chart.draw_series(coords.iter().zip(labels).zip(offsets).map(
        |((&at, (name, figure)), (dx, dy))| {
            let w = label_width(&name, &figure);
            let h = 2 * LABEL_SIZE as i32 + 2;
            EmptyElement::at(at)
                + Rectangle::new(
                    [(dx - 3, dy - 2), (dx + w + 3, dy + h + 2)],
                    WHITE.mix(0.85).filled(),
                )
                + Circle::new((0, 0), 5, POINT.filled())
                + Text::new(name, (dx, dy), name_style.clone())
                + Text::new(
                    figure,
                    (dx, dy + LABEL_SIZE as i32 + 2),
                    figure_style.clone(),
                )
        },
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_cover_the_data() {
        assert_eq!(
            log_ticks(5600.0, 17000.0),
            vec![5000.0, 6000.0, 7000.0, 8000.0, 10000.0, 15000.0, 20000.0]
        );
        assert_eq!(
            log_ticks(0.003, 0.4),
            vec![0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5]
        );
        assert_eq!(tick_label(0.005), "0.005");
        assert_eq!(tick_label(20000.0), "20000");
    }

    #[test]
    fn labels_do_not_overlap() {
        let at = [(100, 100), (110, 100), (120, 104)];
        let labels: Vec<(String, String)> = ["i32f32", "i32f32-root16", "x"]
            .map(|name| (name.to_owned(), "99.995 % exact".to_owned()))
            .into();
        let offsets = place_labels(&at, &labels, &[], (0, 0, 800, 600));
        let boxes: Vec<Box2> = at
            .iter()
            .zip(&offsets)
            .zip(&labels)
            .map(|((&(x, y), &(dx, dy)), (name, figure))| {
                let w = label_width(name, figure);
                (
                    x + dx,
                    y + dy,
                    x + dx + w,
                    y + dy + 2 * LABEL_SIZE as i32 + 2,
                )
            })
            .collect();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                assert!(!overlaps(boxes[i], boxes[j]), "{i} and {j}: {boxes:?}");
            }
        }
    }

    #[test]
    fn the_svg_has_its_labels_as_text() {
        let path = std::env::temp_dir().join(format!("fixray-plot-{}.svg", std::process::id()));
        let points = [
            Point {
                label: "i32f32".into(),
                instructions_per_px: 14101.8,
                exact_percent: 99.995,
            },
            Point {
                label: "i16f16-sat".into(),
                instructions_per_px: 6605.8,
                exact_percent: 97.0,
            },
        ];
        draw(&points, "a test", &path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        for label in [
            "i32f32",
            "99.995 % exact",
            "i16f16-sat",
            "Pareto front",
            "Cortex-M0",
            "a test",
        ] {
            assert!(svg.contains(label), "no {label} in the SVG");
        }
        assert!(svg.contains("<text"));
    }
}
