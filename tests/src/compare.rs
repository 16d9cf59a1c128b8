//! Comparison of a core frame with a reference frame, in Rgb565 as a display
//! would see it.

use core::fmt;

use embedded_graphics::pixelcolor::{Rgb565, Rgb888, RgbColor};

use crate::{
    framebuffer::FrameBuffer,
    reference::{PixelId, RefFrame},
};

/// The unit [`Comparison::max_channel_error`] is measured in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorUnit {
    /// Rgb888 channel units (0..=255): the core's own Rgb888 output was
    /// compared.
    Rgb888,
    /// Raw Rgb565 channel values (R and B 0..=31, G 0..=63): only the core's
    /// Rgb565 output was available.
    Rgb565Raw,
}

/// The pixel with the largest channel error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offender {
    /// Column.
    pub col: u32,
    /// Row.
    pub row: u32,
    /// Its largest channel error, in [`Comparison::error_unit`].
    pub error: u8,
    /// What the reference shows there.
    pub reference_id: PixelId,
    /// The reference colour, in Rgb565.
    pub reference: Rgb565,
    /// The core colour, in Rgb565.
    pub core: Rgb565,
    /// The reference colour in Rgb888.
    pub reference_rgb888: Rgb888,
    /// The core colour in Rgb888, when the core's Rgb888 was compared.
    pub core_rgb888: Option<Rgb888>,
}

/// Figures of one core-vs-reference comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Number of pixels compared.
    pub total: usize,
    /// Pixels whose Rgb565 colours are exactly equal.
    pub exact: usize,
    /// Pixels whose Rgb888 colours are exactly equal, when the core's
    /// Rgb888 output was compared.
    pub exact_rgb888: Option<usize>,
    /// Pixels off by more than one Rgb565 step (raw value) in any channel.
    pub off_by_more_than_one_step: usize,
    /// Of those, the ones with no reference boundary pixel in their 3×3
    /// neighbourhood (itself included): errors geometry can't explain.
    pub off_away_from_boundary: usize,
    /// The largest channel error over all pixels, in `error_unit`.
    pub max_channel_error: u8,
    /// The unit of `max_channel_error` and [`Offender::error`].
    pub error_unit: ErrorUnit,
    /// The first pixel (row-major) with the largest error; `None` when
    /// every pixel matches exactly.
    pub worst: Option<Offender>,
}

/// Issue A's accuracy bar: the least share of pixels, in percent, whose
/// Rgb565 colour is exactly the reference's.
pub const EXACT_PERCENT_MIN: f64 = 99.5;

impl Comparison {
    /// Exactly equal pixels as a percentage of all pixels.
    pub fn exact_percent(&self) -> f64 {
        percent(self.exact, self.total)
    }

    /// Whether the frame holds issue A's bar: at least
    /// [`EXACT_PERCENT_MIN`] % of its pixels exact, and none more than one
    /// step off away from a boundary.
    pub fn holds_bar(&self) -> bool {
        self.exact_percent() >= EXACT_PERCENT_MIN && self.off_away_from_boundary == 0
    }

    /// Panics, naming `what` and showing the figures, unless the frame
    /// holds issue A's bar ([`Comparison::holds_bar`]).
    #[track_caller]
    pub fn assert_holds_bar(&self, what: &str) {
        assert!(
            self.exact_percent() >= EXACT_PERCENT_MIN,
            "{what}: only {:.3} % exact (need {EXACT_PERCENT_MIN} %)\n{self}",
            self.exact_percent()
        );
        assert_eq!(
            self.off_away_from_boundary, 0,
            "{what}: pixels off by more than one step away from any boundary\n{self}"
        );
    }
}

fn percent(count: usize, total: usize) -> f64 {
    if total == 0 {
        100.0
    } else {
        count as f64 * 100.0 / total as f64
    }
}

/// Largest per-channel difference of the raw Rgb565 values.
pub fn rgb565_step_error(a: Rgb565, b: Rgb565) -> u8 {
    a.r()
        .abs_diff(b.r())
        .max(a.g().abs_diff(b.g()))
        .max(a.b().abs_diff(b.b()))
}

/// Largest per-channel difference of two Rgb888 colours.
pub fn rgb888_error(a: Rgb888, b: Rgb888) -> u8 {
    a.r()
        .abs_diff(b.r())
        .max(a.g().abs_diff(b.g()))
        .max(a.b().abs_diff(b.b()))
}

/// For each pixel, row-major: does its id differ from any of its 8
/// neighbours' (a change of object, checker parity or shadow)?
pub fn boundary_map(reference: &RefFrame) -> Vec<bool> {
    map_neighbourhood(
        reference.width(),
        reference.height(),
        |col, row, ncol, nrow| reference.get(col, row).id != reference.get(ncol, nrow).id,
    )
}

/// For each pixel, row-major: is any pixel of its 3×3 neighbourhood (itself
/// included) a boundary pixel of [`boundary_map`]?
pub fn near_boundary_map(reference: &RefFrame) -> Vec<bool> {
    let width = reference.width();
    let boundary = boundary_map(reference);
    let is_boundary = |col: u32, row: u32| boundary[(row * width + col) as usize];
    map_neighbourhood(width, reference.height(), |col, row, ncol, nrow| {
        is_boundary(col, row) || is_boundary(ncol, nrow)
    })
}

/// For each pixel, whether `test(col, row, neighbour_col, neighbour_row)`
/// holds for any in-frame 8-neighbour.
fn map_neighbourhood(
    width: u32,
    height: u32,
    test: impl Fn(u32, u32, u32, u32) -> bool,
) -> Vec<bool> {
    let mut map = Vec::with_capacity(width as usize * height as usize);
    for row in 0..height {
        for col in 0..width {
            let rows = row.saturating_sub(1)..=(row + 1).min(height - 1);
            let hit = rows.into_iter().any(|nrow| {
                let cols = col.saturating_sub(1)..=(col + 1).min(width - 1);
                cols.into_iter().any(|ncol| test(col, row, ncol, nrow))
            });
            map.push(hit);
        }
    }
    map
}

/// Compares the core's Rgb565 frame with the reference. The max error is in
/// raw Rgb565 units, since the core's Rgb888 is not known here.
pub fn compare_rgb565(core: &FrameBuffer<Rgb565>, reference: &RefFrame) -> Comparison {
    compare(reference, core.width(), core.height(), core.pixels(), None)
}

/// Compares the core's Rgb888 frame with the reference: converted to Rgb565
/// (embedded-graphics' conversion) for the counts, and in Rgb888 units for
/// the max error.
pub fn compare_rgb888(core: &FrameBuffer<Rgb888>, reference: &RefFrame) -> Comparison {
    let core_565: Vec<Rgb565> = core.pixels().iter().map(|&c| Rgb565::from(c)).collect();
    compare(
        reference,
        core.width(),
        core.height(),
        &core_565,
        Some(core.pixels()),
    )
}

fn compare(
    reference: &RefFrame,
    width: u32,
    height: u32,
    core_565: &[Rgb565],
    core_888: Option<&[Rgb888]>,
) -> Comparison {
    assert_eq!(
        (width, height),
        (reference.width(), reference.height()),
        "core and reference frames differ in size"
    );
    let near_boundary = near_boundary_map(reference);
    let error_unit = if core_888.is_some() {
        ErrorUnit::Rgb888
    } else {
        ErrorUnit::Rgb565Raw
    };
    let mut comparison = Comparison {
        width,
        height,
        total: reference.pixels().len(),
        exact: 0,
        exact_rgb888: core_888.map(|_| 0),
        off_by_more_than_one_step: 0,
        off_away_from_boundary: 0,
        max_channel_error: 0,
        error_unit,
        worst: None,
    };
    for (index, ref_pixel) in reference.pixels().iter().enumerate() {
        let core = core_565[index];
        let expected = ref_pixel.rgb565();
        let steps = rgb565_step_error(core, expected);
        if steps == 0 {
            comparison.exact += 1;
        }
        if steps > 1 {
            comparison.off_by_more_than_one_step += 1;
            if !near_boundary[index] {
                comparison.off_away_from_boundary += 1;
            }
        }
        let error = match core_888 {
            Some(core_888) => {
                let error = rgb888_error(core_888[index], ref_pixel.rgb);
                if error == 0 {
                    *comparison.exact_rgb888.as_mut().unwrap() += 1;
                }
                error
            }
            None => steps,
        };
        if error > comparison.max_channel_error {
            comparison.max_channel_error = error;
            comparison.worst = Some(Offender {
                col: index as u32 % width,
                row: index as u32 / width,
                error,
                reference_id: ref_pixel.id,
                reference: expected,
                core,
                reference_rgb888: ref_pixel.rgb,
                core_rgb888: core_888.map(|core_888| core_888[index]),
            });
        }
    }
    comparison
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "frame {}x{}: {} pixels",
            self.width, self.height, self.total
        )?;
        writeln!(
            f,
            "  exactly equal (Rgb565): {} ({:.3} %)",
            self.exact,
            self.exact_percent()
        )?;
        if let Some(exact_888) = self.exact_rgb888 {
            writeln!(
                f,
                "  exactly equal (Rgb888): {} ({:.3} %)",
                exact_888,
                percent(exact_888, self.total)
            )?;
        }
        writeln!(
            f,
            "  off by > 1 Rgb565 step: {}",
            self.off_by_more_than_one_step
        )?;
        writeln!(
            f,
            "  of those, not within 1 px of a reference boundary: {}",
            self.off_away_from_boundary
        )?;
        let unit = match self.error_unit {
            ErrorUnit::Rgb888 => "Rgb888 units",
            ErrorUnit::Rgb565Raw => "raw Rgb565 units",
        };
        writeln!(f, "  max channel error: {} {unit}", self.max_channel_error)?;
        match &self.worst {
            Some(worst) => {
                write!(
                    f,
                    "  worst at (col {}, row {}): reference {:?} shows ",
                    worst.col, worst.row, worst.reference_id
                )?;
                match worst.core_rgb888 {
                    Some(core) => write!(f, "{:?}, core {core:?}", worst.reference_rgb888),
                    None => write!(f, "{:?}, core {:?}", worst.reference, worst.core),
                }
            }
            None => write!(f, "  worst: none (all pixels exact)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{render_reference, RefScene};
    use embedded_graphics::draw_target::DrawTarget;
    use embedded_graphics::{geometry::Point, Pixel};

    /// The reference itself as a core Rgb888 frame.
    fn reference_as_core(reference: &RefFrame) -> FrameBuffer<Rgb888> {
        let mut frame = FrameBuffer::new(reference.width(), reference.height(), Rgb888::BLACK);
        for row in 0..reference.height() {
            for col in 0..reference.width() {
                let pixel = Pixel(
                    Point::new(col as i32, row as i32),
                    reference.get(col, row).rgb,
                );
                frame.draw_iter([pixel]).unwrap();
            }
        }
        frame
    }

    #[test]
    fn counts_errors_and_splits_them_by_boundary() {
        let reference = render_reference(&RefScene::table(), 48, 36);
        let near = near_boundary_map(&reference);
        let index_where = |wanted: bool| near.iter().position(|&n| n == wanted).unwrap();
        let (smooth, edge) = (index_where(false), index_where(true));
        let at = |index: usize| Point::new(index as i32 % 48, index as i32 / 48);

        let mut core = reference_as_core(&reference);
        let identical = compare_rgb888(&core, &reference);
        assert_eq!(identical.exact, identical.total);
        assert_eq!(identical.worst, None);

        // 40 Rgb888 units off: more than one Rgb565 step in every channel.
        let away = |c: u8| if c < 128 { c + 40 } else { c - 40 };
        let shift = |c: Rgb888| Rgb888::new(away(c.r()), away(c.g()), away(c.b()));
        for index in [smooth, edge] {
            let colour = shift(reference.pixels()[index].rgb);
            core.draw_iter([Pixel(at(index), colour)]).unwrap();
        }
        let off = compare_rgb888(&core, &reference);
        assert_eq!(off.exact, off.total - 2);
        assert_eq!(off.off_by_more_than_one_step, 2);
        assert_eq!(off.off_away_from_boundary, 1);
        assert_eq!(off.max_channel_error, 40);
        assert_eq!(off.error_unit, ErrorUnit::Rgb888);
        let worst = off.worst.unwrap();
        assert_eq!(
            at(smooth.min(edge)),
            Point::new(worst.col as i32, worst.row as i32)
        );
    }

    fn steps_of(a: u8, b: u8) -> u8 {
        rgb565_step_error(
            Rgb565::from(Rgb888::new(a, a, a)),
            Rgb565::from(Rgb888::new(b, b, b)),
        )
    }

    /// The accuracy bar allows one Rgb565 step anywhere. This is why that
    /// bar is about arithmetic error and not about quantisation luck: an
    /// Rgb888 error of up to 4 units can never cost more than one step
    /// (G's thresholds are 255/63 ≈ 4.05 apart), while 5 units can.
    #[test]
    fn one_step_covers_rgb888_errors_up_to_four() {
        for a in 0..=255u8 {
            for b in a..=a.saturating_add(4) {
                assert!(steps_of(a, b) <= 1, "{a} vs {b}");
            }
        }
        assert!((0..=250u8).any(|a| steps_of(a, a + 5) == 2));
    }
}
