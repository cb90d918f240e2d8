//! A seed's outline as the bench gives it (MODEL §13.1): a CSV of traced
//! points, or a photograph or scan of the seed on a contrasting background.
//! Both end as a checked polygon in mm in the seed's frame (`y` along the
//! span from the nut end to the tip, `x` from the leading to the trailing
//! edge), which [`crate::config::MeasuredConfig::outline_mm`] holds.
//!
//! Reads files only when called; every input is a regular file under a
//! size limit.

use crate::error::{Error, Result};
use crate::plane;

/// Largest image file accepted [bytes].
pub const MAX_IMAGE_BYTES: u64 = 200_000_000;
/// Most pixels of an image accepted (a 12 000 × 10 000 scan).
pub const MAX_PIXELS: u64 = 120_000_000;

pub use crate::plane::{outline_from_csv, MAX_CSV_BYTES};

/// The least isoperimetric quotient `4πA/P²` of a traced region taken
/// for a seed (a disc has 1, a maple seed about 0.4, a 50 : 1 strip 0.06
/// with its pixel staircase; noise far below).
pub const MIN_COMPACTNESS: f64 = 0.02;

/// The least share of what a traced region's outer edge encloses that its
/// pixels fill (an opaque seed's silhouette: all of it).
pub const MIN_SOLIDITY: f64 = 0.7;

/// Most decoded bytes of an image: the `image` crate's own default limit.
pub const DECODE_LIMIT_BYTES: u64 = 512 * 1024 * 1024;

/// Most pixels a JPEG can hold per byte of its file: an 8 × 8 block of one
/// grey level takes at least two bits of entropy-coded data (its DC
/// difference and the end of block, each at least one bit of a Huffman
/// code), so no JPEG holds more than 256 pixels a byte, colour or grey.
pub const JPEG_PIXELS_PER_BYTE: u64 = 256;

/// Whether `bytes` are a whole JPEG: its marker segments walked from the
/// start of image to the end-of-image marker (`FF D9`), the entropy-coded
/// data after each start of scan skipped up to the next marker (inside it
/// `FF` is followed by `00` or a restart marker `D0`–`D7`). A file that
/// stops before its end-of-image marker was cut short.
pub fn jpeg_is_whole(bytes: &[u8]) -> std::result::Result<(), String> {
    let early =
        || Err("the JPEG ends early (no end-of-image marker): the file is cut short".into());
    if bytes.len() < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8 {
        return Err("not a JPEG image (no start-of-image marker)".into());
    }
    let mut i = 2usize;
    loop {
        // The next marker: 0xFF (fill bytes allowed), then its code.
        if i < bytes.len() && bytes[i] != 0xFF {
            return Err(format!(
                "a JPEG marker was expected at byte {i}: the file is damaged"
            ));
        }
        while i < bytes.len() && bytes[i] == 0xFF {
            i += 1;
        }
        let Some(&code) = bytes.get(i) else {
            return early();
        };
        i += 1;
        match code {
            0xD9 => return Ok(()),
            // Markers without a length: restart markers, TEM.
            0xD0..=0xD7 | 0x01 => continue,
            _ => {}
        }
        let Some(len) = bytes
            .get(i..i + 2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]) as usize)
        else {
            return early();
        };
        if len < 2 {
            return Err(format!(
                "a JPEG segment at byte {i} has length {len}: the file is damaged"
            ));
        }
        i += len;
        if i > bytes.len() {
            return early();
        }
        if code == 0xDA {
            // Entropy-coded data up to the next marker that is not a
            // stuffed byte or a restart.
            loop {
                match bytes.get(i) {
                    None => return early(),
                    Some(0xFF) => match bytes.get(i + 1) {
                        None => return early(),
                        Some(0x00) | Some(0xD0..=0xD7) => i += 2,
                        Some(0xFF) => i += 1,
                        Some(_) => break,
                    },
                    Some(_) => i += 1,
                }
            }
        }
    }
}

/// The scale of an image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImageScale {
    /// Millimetres per pixel.
    MmPerPixel(f64),
    /// The seed's overall length (nut end to tip) [mm].
    LengthMm(f64),
}

impl ImageScale {
    /// `frame`, an outline in the seed's frame in some unit (nut end at
    /// `y = 0`), in mm at this scale, with the mm per `unit` used: checked
    /// finite and positive, and the seed it gives within
    /// [`plane::SEED_LENGTH_MM`]; `hint` names what to check otherwise. The
    /// photograph's pixels and an outline table's come here alike.
    pub fn apply(
        self,
        frame: &[[f64; 2]],
        unit: &str,
        hint: &str,
    ) -> std::result::Result<(Vec<[f64; 2]>, f64), String> {
        let length = frame.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
        let per = match self {
            ImageScale::MmPerPixel(s) => s,
            ImageScale::LengthMm(l) => l / length,
        };
        if !(per.is_finite() && per > 0.0) {
            return Err(format!("the scale must be a finite number > 0, not {per}"));
        }
        let mm = length * per;
        let (lo, hi) = plane::SEED_LENGTH_MM;
        if !(lo..=hi).contains(&mm) {
            return Err(format!(
                "at {} mm per {unit} the seed would be {} mm long, outside the {lo}..={hi} mm \
                 of any seed: check {hint}",
                crate::table::fmt_sig(per, 6),
                crate::table::fmt_sig(mm, 6)
            ));
        }
        Ok((
            frame.iter().map(|q| [q[0] * per, q[1] * per]).collect(),
            per,
        ))
    }
}

/// How a traced image was read.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageTrace {
    /// The outline in the seed's frame [mm], nut end at `y = 0`.
    pub outline_mm: Vec<[f64; 2]>,
    /// The scale used [mm per pixel].
    pub mm_per_pixel: f64,
    /// Otsu's threshold on the grey levels (0–255).
    pub threshold: u8,
    /// Pixels of the seed's region.
    pub pixels: u64,
    /// Angle of the span axis in the image, from the image's x axis
    /// (right) towards its y axis (down) [deg].
    pub axis_deg: f64,
    /// Points of the traced boundary before simplification.
    pub traced_points: usize,
}

/// Traces the seed in an image (MODEL §13.1): grey levels thresholded by
/// Otsu's method (the seed is the class that does not hold most of the
/// image's border), the largest connected region kept, its pixel boundary
/// traced and simplified to half a pixel, turned so that its long
/// principal axis is the span. The nut end is taken at the end of the span
/// farther from the area centroid (the wing is broad towards the tip) and
/// the leading edge on the side opposite the chordwise skew (the trailing
/// edge bulges); `flip_span` and `flip_chord` turn either choice over.
pub fn outline_from_image(
    path: &std::path::Path,
    scale: ImageScale,
    flip_span: bool,
    flip_chord: bool,
) -> Result<ImageTrace> {
    let name = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(Error::Request(format!("{name}: not a regular file")));
    }
    if meta.len() > MAX_IMAGE_BYTES {
        return Err(Error::Request(format!(
            "{name}: {} bytes, more than the {MAX_IMAGE_BYTES} an image may have",
            meta.len()
        )));
    }
    let reader = image::ImageReader::open(path)
        .map_err(|e| Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?;
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| Error::Request(format!("{name}: not a PNG or JPEG image ({e})")))?;
    if w as u64 * h as u64 > MAX_PIXELS {
        return Err(Error::Request(format!(
            "{name}: {w} x {h} pixels, more than {MAX_PIXELS}; scale the image down"
        )));
    }
    let reader = image::ImageReader::open(path)
        .map_err(|e| Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?;
    if reader.format() == Some(image::ImageFormat::Jpeg) {
        // A JPEG decoder fills the part of a truncated file it never got
        // with grey, which would be traced as seed; and a JPEG's header can
        // claim any size. Both are checked before decoding.
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        jpeg_is_whole(&bytes).map_err(|why| Error::Request(format!("{name}: {why}")))?;
        let most = JPEG_PIXELS_PER_BYTE * bytes.len() as u64;
        if w as u64 * h as u64 > most {
            return Err(Error::Request(format!(
                "{name}: its header claims {w} x {h} pixels, more than a JPEG of {} bytes can \
                 hold (at most {JPEG_PIXELS_PER_BYTE} pixels a byte): the file is damaged",
                bytes.len()
            )));
        }
    }
    let img = reader
        .decode()
        .map_err(|e| match e {
            image::ImageError::Limits(_) => Error::Request(format!(
                "{name}: {w} x {h} pixels is too large to decode: samara decodes at most \
                 {} MB of pixels (a 16-bit RGBA image takes 8 bytes a pixel, 8-bit grey one); \
                 save it as 8-bit grey or scale it down",
                DECODE_LIMIT_BYTES / 1_000_000
            )),
            other => Error::Request(format!("{name}: not a PNG or JPEG image ({other})")),
        })?
        .to_luma8();
    trace_gray(&name, &img, scale, flip_span, flip_chord)
}

/// [`outline_from_image`] on grey levels already in memory.
pub fn trace_gray(
    name: &str,
    img: &image::GrayImage,
    scale: ImageScale,
    flip_span: bool,
    flip_chord: bool,
) -> Result<ImageTrace> {
    let bad = |msg: String| Error::Request(format!("{name}: {msg}"));
    let (w, h) = img.dimensions();
    if w < 3 || h < 3 {
        return Err(bad(format!("{w} x {h} pixels is too small to hold a seed")));
    }
    let level = imageproc::contrast::otsu_level(img);
    // Which class is the background: the one most of the border is in.
    let dark = |x: u32, y: u32| img.get_pixel(x, y).0[0] <= level;
    let mut border_dark = 0u64;
    let mut border = 0u64;
    for x in 0..w {
        for y in [0, h - 1] {
            border += 1;
            border_dark += dark(x, y) as u64;
        }
    }
    for y in 1..h - 1 {
        for x in [0, w - 1] {
            border += 1;
            border_dark += dark(x, y) as u64;
        }
    }
    let seed_is_dark = 2 * border_dark < border;
    // The seed's pixels as runs along the rows, joined into 8-connected
    // regions by union–find on the runs (a silhouette has few runs a row,
    // so this is one pass over the pixels).
    let raw = img.as_raw();
    let mut runs: Vec<(u32, u32, u32)> = Vec::new(); // (y, x0, x1) inclusive
    let mut row_start = Vec::with_capacity(h as usize + 1);
    for y in 0..h {
        row_start.push(runs.len());
        let row = &raw[(y * w) as usize..((y + 1) * w) as usize];
        let mut x = 0usize;
        while x < row.len() {
            if (row[x] <= level) == seed_is_dark {
                let x0 = x;
                while x < row.len() && (row[x] <= level) == seed_is_dark {
                    x += 1;
                }
                runs.push((y, x0 as u32, x as u32 - 1));
            } else {
                x += 1;
            }
        }
    }
    row_start.push(runs.len());
    let mut parent: Vec<usize> = (0..runs.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for y in 1..h as usize {
        let (mut i, mut j) = (row_start[y - 1], row_start[y]);
        while i < row_start[y] && j < row_start[y + 1] {
            let (a, b) = (runs[i], runs[j]);
            // Touching, diagonally included.
            if a.1 <= b.2 + 1 && b.1 <= a.2 + 1 {
                let (ra, rb) = (root(&mut parent, i), root(&mut parent, j));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
            if a.2 < b.2 {
                i += 1;
            } else {
                j += 1;
            }
        }
    }
    // Sizes and boxes (x0, x1, y0, y1) by region root.
    let mut sizes: Vec<u64> = vec![0; runs.len()];
    let mut boxes: Vec<[u32; 4]> = vec![[u32::MAX, 0, u32::MAX, 0]; runs.len()];
    let mut of_run = vec![0usize; runs.len()];
    for k in 0..runs.len() {
        let r = root(&mut parent, k);
        of_run[k] = r;
        let (y, x0, x1) = runs[k];
        sizes[r] += (x1 - x0 + 1) as u64;
        let b = &mut boxes[r];
        b[0] = b[0].min(x0);
        b[1] = b[1].max(x1);
        b[2] = b[2].min(y);
        b[3] = b[3].max(y);
    }
    let Some((best, &largest)) = sizes.iter().enumerate().max_by_key(|(_, &n)| n) else {
        return Err(bad(
            "no seed found: the image has a single grey level after thresholding; photograph \
             the seed on a contrasting background"
                .into(),
        ));
    };
    let similar = sizes.iter().filter(|&&n| 2 * n >= largest).count();
    if similar > 1 {
        return Err(bad(format!(
            "{similar} regions of similar size: crop the image to one seed"
        )));
    }
    if largest < 100 {
        return Err(bad(format!(
            "the largest region has only {largest} pixels: no seed found"
        )));
    }
    let [bx0, bx1, by0, by1] = boxes[best];
    // The region alone, cropped to its box with a margin of one pixel:
    // the moments and the contour look at nothing else.
    let (cw, ch) = ((bx1 - bx0 + 3) as usize, (by1 - by0 + 3) as usize);
    let mut region = vec![false; cw * ch];
    for (k, &(y, x0, x1)) in runs.iter().enumerate() {
        if of_run[k] == best {
            let row = (y - by0 + 1) as usize * cw;
            for x in x0..=x1 {
                region[row + (x - bx0 + 1) as usize] = true;
            }
        }
    }
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < cw
            && (y as usize) < ch
            && region[y as usize * cw + x as usize]
    };
    // Pixel coordinates of the crop: image x = crop x + bx0 - 1.
    let (ox, oy) = (bx0 as f64 - 1.0, by0 as f64 - 1.0);
    let boundary: Vec<[f64; 2]> = region_contour(cw as u32, ch as u32, &inside)
        .into_iter()
        .map(|q| [q[0] + ox, q[1] + oy])
        .collect();
    let traced_points = boundary.len();
    // A silhouette is compact: its isoperimetric quotient 4πA/P² is about
    // 0.4 for a maple seed and above 0.1 for a wing fifty times longer than
    // wide. The largest region of noise or texture is a ragged cluster far
    // below; it is refused for what it is, before any later check blames
    // the nut or the vein.
    let perimeter: f64 = (0..boundary.len())
        .map(|i| {
            let (a, b) = (boundary[i], boundary[(i + 1) % boundary.len()]);
            (a[0] - b[0]).hypot(a[1] - b[1])
        })
        .sum();
    let quotient = 4.0 * std::f64::consts::PI * largest as f64 / (perimeter * perimeter);
    // And solid: its pixels fill what its outer edge encloses (a seed's
    // silhouette 1.0; the largest cluster of noise about half).
    let solidity = largest as f64 / (0.5 * plane::signed_area2(&boundary).abs());
    if quotient < MIN_COMPACTNESS || solidity < MIN_SOLIDITY {
        return Err(bad(format!(
            "the largest region is not a seed's silhouette: its edge is {:.0} pixels long for \
             {largest} pixels of area (4πA/P² = {quotient:.3}, a seed's is above 0.1) and they \
             fill {:.0} % of what its edge encloses, as in noise or a textured background; \
             photograph the seed on a plain, contrasting background",
            perimeter,
            100.0 * solidity
        )));
    }
    // A region that reaches the image's edge is cut by it: its traced
    // edge there is the frame, not the seed's outline.
    if bx0 == 0 || by0 == 0 || bx1 == w - 1 || by1 == h - 1 {
        return Err(bad(
            "the seed touches the image's edge: the photograph must show all of it, with \
             background on every side"
                .into(),
        ));
    }
    let simplified = plane::simplify(&boundary, 0.5);

    // Principal axes and skews from the region's pixels (image frame).
    let pixels = || {
        region
            .iter()
            .enumerate()
            .filter(|(_, &r)| r)
            .map(|(k, _)| ((k % cw) as f64 + 0.5 + ox, (k / cw) as f64 + 0.5 + oy))
    };
    let (mut n, mut sx, mut sy) = (0.0f64, 0.0, 0.0);
    for (x, y) in pixels() {
        n += 1.0;
        sx += x;
        sy += y;
    }
    let (cx, cy) = (sx / n, sy / n);
    let (mut cxx, mut cyy, mut cxy) = (0.0, 0.0, 0.0);
    for (x, y) in pixels() {
        let (dx, dy) = (x - cx, y - cy);
        cxx += dx * dx;
        cyy += dy * dy;
        cxy += dx * dy;
    }
    // The long axis: the eigenvector of the larger eigenvalue.
    let angle = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
    // The chordwise third moment of the pixels (its sign is the rule's).
    let skew = |fx: f64, fy: f64| {
        pixels()
            .map(|(x, y)| {
                let d = (x - cx) * fx + (y - cy) * fy;
                d * d * d
            })
            .sum::<f64>()
    };
    let (seed_frame, reading) =
        plane::orient_outline(&simplified, (cx, cy), angle, &skew, flip_span, flip_chord);
    let (outline, mm_per_px) = scale
        .apply(&seed_frame, "pixel", "--mm-per-pixel or --length-mm")
        .map_err(bad)?;
    let outline = plane::validate(name, outline, &|k| format!("traced point {}", k + 1))?;
    Ok(ImageTrace {
        outline_mm: outline,
        mm_per_pixel: mm_per_px,
        threshold: level,
        pixels: largest,
        axis_deg: reading.axis_deg,
        traced_points,
    })
}

/// The outer boundary of a region of pixels by marching squares on the
/// pixel centres (the contour at half way between inside and outside), in
/// pixel coordinates. Diagonal neighbours are joined, as the region's
/// 8-connected labelling joins them, and the contour never touches itself.
fn region_contour(w: u32, h: u32, inside: &dyn Fn(i64, i64) -> bool) -> Vec<[f64; 2]> {
    use std::collections::HashMap;
    // Edge points: the horizontal edge from centre (x, y) to (x + 1, y) is
    // `2 k`, the vertical one from (x, y) to (x, y + 1) is `2 k + 1`, with
    // k the index of (x, y) in the grid padded by one on every side.
    let (w, h) = (w as i64, h as i64);
    let key = |x: i64, y: i64, vertical: bool| -> u64 {
        (2 * ((y + 1) * (w + 2) + (x + 1)) + vertical as i64) as u64
    };
    let point = |k: u64| -> [f64; 2] {
        let (c, vertical) = ((k / 2) as i64, k % 2 == 1);
        let (x, y) = (c % (w + 2) - 1, c / (w + 2) - 1);
        if vertical {
            [x as f64 + 0.5, y as f64 + 1.0]
        } else {
            [x as f64 + 1.0, y as f64 + 0.5]
        }
    };
    let mut links: HashMap<u64, [u64; 2]> = HashMap::new();
    let mut link = |a: u64, b: u64| {
        for (p, q) in [(a, b), (b, a)] {
            let e = links.entry(p).or_insert([u64::MAX; 2]);
            if e[0] == u64::MAX {
                e[0] = q;
            } else {
                e[1] = q;
            }
        }
    };
    for y in -1..h {
        for x in -1..w {
            let (tl, tr, br, bl) = (
                inside(x, y),
                inside(x + 1, y),
                inside(x + 1, y + 1),
                inside(x, y + 1),
            );
            let case = (tl as u8) << 3 | (tr as u8) << 2 | (br as u8) << 1 | bl as u8;
            if case == 0 || case == 15 {
                continue;
            }
            let (t, b) = (key(x, y, false), key(x, y + 1, false));
            let (l, r) = (key(x, y, true), key(x + 1, y, true));
            match case {
                1 | 14 => link(l, b),
                2 | 13 => link(b, r),
                3 | 12 => link(l, r),
                4 | 11 => link(t, r),
                6 | 9 => link(t, b),
                7 | 8 => link(l, t),
                // Saddles: the inside corners are joined through the cell.
                5 => {
                    link(l, t);
                    link(b, r);
                }
                _ => {
                    link(t, r);
                    link(l, b);
                }
            }
        }
    }
    // Walk every loop; the outer boundary encloses the most area.
    let mut seen: HashMap<u64, ()> = HashMap::with_capacity(links.len());
    let mut best: Vec<[f64; 2]> = Vec::new();
    let mut best_area = 0.0;
    let mut starts: Vec<u64> = links.keys().copied().collect();
    starts.sort_unstable();
    for s in starts {
        if seen.contains_key(&s) {
            continue;
        }
        let mut chain = Vec::new();
        let (mut prev, mut cur) = (u64::MAX, s);
        loop {
            seen.insert(cur, ());
            chain.push(point(cur));
            let [a, b] = links[&cur];
            let next = if a != prev { a } else { b };
            prev = cur;
            cur = next;
            if cur == s || cur == u64::MAX || seen.contains_key(&cur) {
                break;
            }
        }
        let area = plane::signed_area2(&chain).abs();
        if area > best_area {
            best_area = area;
            best = chain;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contour_of_a_block_of_pixels_cuts_only_its_corners() {
        // A 4 x 3 block: the contour through the edge midpoints encloses
        // the block's 12 pixels less an eighth of a pixel cut at each of
        // its 4 corners: 11.5.
        let inside = |x: i64, y: i64| (2..6).contains(&x) && (3..6).contains(&y);
        let b = region_contour(10, 10, &inside);
        let area = plane::signed_area2(&b).abs() / 2.0;
        assert!((area - 11.5).abs() < 1e-12, "{area} {b:?}");
        // Pixels touching only at a corner are one region, whose contour
        // passes between them without touching itself.
        let px = [(2, 2), (3, 3)];
        let inside = |x: i64, y: i64| px.contains(&(x, y));
        let b = region_contour(6, 6, &inside);
        let ok = plane::validate("t", b, &|k| k.to_string()).unwrap();
        assert!(ok.len() >= 6);
    }
}
