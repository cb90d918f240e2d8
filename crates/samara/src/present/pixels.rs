//! The pixel buffers of the PNG figures, handed from one figure to the
//! next instead of allocated afresh.

/// Pixel buffers of figures drawn, handed to the next ones: a fresh bitmap
/// is megabytes of new pages, and the kernel's faults for them cost about
/// as much as drawing into it. At most [`PIXELS_KEPT`], and emptied by
/// [`release_pixels`] once a folder's figures are drawn, so that a
/// long-lived process (Python) keeps none between commands.
static PIXELS: std::sync::Mutex<Vec<Vec<u8>>> = std::sync::Mutex::new(Vec::new());

/// Most pixel buffers kept (one per figure drawn at once on two cores,
/// and room for more).
const PIXELS_KEPT: usize = 4;

/// A pixel buffer of `len` bytes (its contents are whatever the last
/// figure left: every figure fills its area first).
pub(crate) fn take_pixels(len: usize) -> Vec<u8> {
    let kept = PIXELS.lock().ok().and_then(|mut p| p.pop());
    let mut v = kept.unwrap_or_default();
    v.resize(len, 0);
    v
}

/// Keeps `pixels` for the next figure.
pub(crate) fn give_back_pixels(pixels: Vec<u8>) {
    if let Ok(mut p) = PIXELS.lock() {
        if p.len() < PIXELS_KEPT {
            p.push(pixels);
        }
    }
}

/// Frees the kept pixel buffers.
pub(crate) fn release_pixels() {
    if let Ok(mut p) = PIXELS.lock() {
        p.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Result;
    use crate::present::chart::*;
    use plotters::coord::Shift;
    use plotters::prelude::*;
    use std::path::Path;

    /// A small drawing: white, with one filled square.
    fn draw(dir: &Path) -> Result<FigureInfo> {
        Ok(render!(dir, "square", (64, 48), |root| {
            root.draw(&Rectangle::new([(8, 8), (24, 24)], BLUE.filled()))
                .map_err(de)?;
            Ok(FigureInfo {
                name: "square".into(),
                caption: String::new(),
                panels: Vec::new(),
                masked: Vec::new(),
                invalid: Vec::new(),
            })
        }))
    }

    #[test]
    fn a_reused_pixel_buffer_draws_the_same_figure_as_a_fresh_one() {
        let fresh = tempfile::tempdir().unwrap();
        let reused = tempfile::tempdir().unwrap();
        let (f, r) = (fresh.path().to_path_buf(), reused.path().to_path_buf());
        std::thread::spawn(move || draw(&f).unwrap())
            .join()
            .unwrap();
        // What a larger figure before it left.
        give_back_pixels(vec![0x5a; 3 * 300 * 200]);
        draw(&r).unwrap();
        for ext in ["png", "svg"] {
            let a = std::fs::read(fresh.path().join(format!("square.{ext}"))).unwrap();
            let b = std::fs::read(reused.path().join(format!("square.{ext}"))).unwrap();
            assert_eq!(a, b, "square.{ext}");
        }
    }
}
