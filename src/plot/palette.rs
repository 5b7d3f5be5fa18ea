//! A fixed 256-colour palette for the GIF and a lookup table from RGB into it.
//!
//! One global palette instead of one trained per frame (NeuQuant, which took most of the
//! time of writing a GIF): the scene's own colours exactly, the blends that its text and
//! translucent strokes produce, and a 6 × 6 × 6 colour cube for anything else. Pixels are
//! mapped through a table indexed by their 5-bit-per-channel colour, built once per GIF.

use plotters::style::RGBColor;

/// Number of palette entries (the most a GIF palette holds).
const SIZE: usize = 256;

/// Bits kept per channel in the lookup table.
const BITS: u32 = 5;

/// A palette and its lookup table.
pub(crate) struct Palette {
    /// `SIZE` entries as consecutive RGB bytes (the GIF's global colour table).
    rgb: Vec<u8>,
    /// Palette index for every 15-bit colour `(r >> 3) << 10 | (g >> 3) << 5 | (b >> 3)`.
    lut: Vec<u8>,
}

fn bin(c: [u8; 3]) -> usize {
    let s = 8 - BITS;
    (usize::from(c[0] >> s) << (2 * BITS))
        | (usize::from(c[1] >> s) << BITS)
        | usize::from(c[2] >> s)
}

fn blend(a: [u8; 3], b: [u8; 3], t: f64) -> [u8; 3] {
    let m = |x: u8, y: u8| (f64::from(x) * (1.0 - t) + f64::from(y) * t).round() as u8;
    [m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2])]
}

impl Palette {
    /// A palette holding `exact` (mapped exactly: a pixel of one of these colours keeps it),
    /// the blends of each exact colour with the first two (`backgrounds`, e.g. white and the
    /// ground) at ¼, ½ and ¾, and a colour cube filling the rest.
    pub(crate) fn new(exact: &[RGBColor], backgrounds: [RGBColor; 2]) -> Self {
        let rgb_of = |c: &RGBColor| [c.0, c.1, c.2];
        let mut colors: Vec<[u8; 3]> = Vec::with_capacity(SIZE);
        let push = |c: [u8; 3], colors: &mut Vec<[u8; 3]>| {
            if colors.len() < SIZE && !colors.contains(&c) {
                colors.push(c);
            }
        };
        for c in exact {
            push(rgb_of(c), &mut colors);
        }
        let exact_count = colors.len();
        for c in exact {
            for bg in &backgrounds {
                for t in [0.25, 0.5, 0.75] {
                    push(blend(rgb_of(c), rgb_of(bg), t), &mut colors);
                }
            }
        }
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    push([51 * r, 51 * g, 51 * b], &mut colors);
                }
            }
        }
        let mut lut = vec![0u8; 1 << (3 * BITS)];
        let half = 1u8 << (7 - BITS);
        for (i, slot) in lut.iter_mut().enumerate() {
            let channel = |shift: u32| ((((i >> shift) & 31) as u8) << (8 - BITS)) | half;
            let centre = [channel(2 * BITS), channel(BITS), channel(0)];
            let dist = |c: &[u8; 3]| {
                (0..3)
                    .map(|k| (i32::from(c[k]) - i32::from(centre[k])).pow(2))
                    .sum::<i32>()
            };
            let best = (0..colors.len())
                .min_by_key(|&j| dist(&colors[j]))
                .unwrap_or(0);
            *slot = best as u8;
        }
        // A bin that holds an exact colour maps to it, whatever lies nearer its centre.
        for (j, c) in colors.iter().enumerate().take(exact_count) {
            lut[bin(*c)] = j as u8;
        }
        let mut rgb = Vec::with_capacity(3 * SIZE);
        for c in &colors {
            rgb.extend_from_slice(c);
        }
        rgb.resize(3 * SIZE, 0);
        Palette { rgb, lut }
    }

    /// The palette as consecutive RGB bytes (256 entries).
    pub(crate) fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// Appends the palette index of every RGB pixel of `pixels` to `out`.
    pub(crate) fn map_into(&self, pixels: &[u8], out: &mut Vec<u8>) {
        out.extend(
            pixels
                .chunks_exact(3)
                .map(|p| self.lut[bin([p[0], p[1], p[2]])]),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_colours_map_to_themselves_and_others_to_a_near_entry() {
        let exact = [
            RGBColor(255, 255, 255),
            RGBColor(40, 40, 40),
            RGBColor(31, 119, 180),
        ];
        let p = Palette::new(&exact, [exact[0], RGBColor(232, 226, 214)]);
        assert_eq!(p.rgb().len(), 3 * SIZE);
        let mut idx = Vec::new();
        p.map_into(
            &[255, 255, 255, 40, 40, 40, 31, 119, 180, 100, 30, 200],
            &mut idx,
        );
        let entry = |i: u8| &p.rgb()[3 * usize::from(i)..3 * usize::from(i) + 3];
        assert_eq!(entry(idx[0]), [255, 255, 255]);
        assert_eq!(entry(idx[1]), [40, 40, 40]);
        assert_eq!(entry(idx[2]), [31, 119, 180]);
        // An arbitrary colour lands within the cube's half-spacing (plus the bin width).
        let e = entry(idx[3]);
        for (a, b) in e.iter().zip([100u8, 30, 200]) {
            assert!((i32::from(*a) - i32::from(b)).abs() <= 26 + 8, "{e:?}");
        }
    }
}
