//! Photos in and images out: the one place that decodes and encodes images.

use crate::error::{Error, Result};
use std::path::Path;

/// Largest photo [`read_photo`] decodes, in pixels (100 Mpx: a 3 x 8-bit
/// image of 300 MB). A header claiming more is refused before any pixel
/// memory is allocated.
pub const MAX_PHOTO_PIXELS: u64 = 100_000_000;

/// Read a side photo (PNG or JPEG) as RGB; errors name the file and say
/// whether it is unreadable, of another format, too large, or damaged.
pub fn read_photo(path: &Path) -> Result<image::RgbImage> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let format = match image::guess_format(&bytes) {
        Ok(f @ (image::ImageFormat::Png | image::ImageFormat::Jpeg)) => f,
        Ok(f) => {
            return Err(Error::Image {
                file: path.to_path_buf(),
                reason: format!("{f:?} images are not supported; give a PNG or JPEG photo"),
            })
        }
        Err(_) => {
            return Err(Error::Image {
                file: path.to_path_buf(),
                reason: "not a PNG or JPEG image (unrecognised content)".into(),
            })
        }
    };
    if format == image::ImageFormat::Jpeg {
        if let Some(at) = jpeg_truncated_at(&bytes) {
            return Err(Error::Image {
                file: path.to_path_buf(),
                reason: format!(
                    "the JPEG is truncated: its {at} bytes end without the end-of-image marker (FF D9), \
                     so the missing rows would decode as flat grey; copy or export the photo again"
                ),
            });
        }
    }
    let damaged = |e: image::ImageError| Error::Image {
        file: path.to_path_buf(),
        reason: format!("{e} (the file is damaged or not a supported image)"),
    };
    let reader = image::ImageReader::with_format(std::io::Cursor::new(&bytes), format);
    let (w, h) = reader.into_dimensions().map_err(damaged)?;
    if u64::from(w) * u64::from(h) > MAX_PHOTO_PIXELS {
        return Err(Error::Image {
            file: path.to_path_buf(),
            reason: format!(
                "the header says {w} x {h} px; photos of more than {} Mpx are refused before decoding (a damaged header, or scale the photo down)",
                MAX_PHOTO_PIXELS / 1_000_000
            ),
        });
    }
    let img = image::load_from_memory_with_format(&bytes, format).map_err(damaged)?;
    let img = img.to_rgb8();
    let tail = uniform_tail_rows(&img);
    // A photo that is one colour throughout is left to the contour stage
    // ("no block found", "all black").
    if tail >= min_flat_tail_rows(img.height()) && tail < img.height() {
        let p = img.get_pixel(0, img.height() - 1).0;
        return Err(Error::Image {
            file: path.to_path_buf(),
            reason: format!(
                "the last {tail} of {} rows are one flat colour ({}, {}, {}) (limit: {} rows, {:.0} % of the height): \
                 a truncated or damaged file decodes so; copy or export the photo again \
                 (if the photo really ends in a flat band, crop it away)",
                img.height(),
                p[0],
                p[1],
                p[2],
                min_flat_tail_rows(img.height()),
                100.0 * FLAT_TAIL_MAX_FRACTION
            ),
        });
    }
    Ok(img)
}

/// Largest share of a photo's height that may end in rows of one flat
/// colour. A decoder fills the part of a truncated file it could not read
/// with one colour (grey); a camera photo has sensor noise in every row, so
/// even a dark or overexposed band is not exactly flat over 2 % of the
/// height (16 rows of an 800-row photo).
pub const FLAT_TAIL_MAX_FRACTION: f64 = 0.02;

/// Fewest flat tail rows that are refused in a photo of `height` rows
/// ([`FLAT_TAIL_MAX_FRACTION`], at least 4 rows).
fn min_flat_tail_rows(height: u32) -> u32 {
    ((FLAT_TAIL_MAX_FRACTION * height as f64).ceil() as u32).max(4)
}

/// Number of rows at the bottom of `img` whose pixels all equal the
/// bottom-left pixel.
pub fn uniform_tail_rows(img: &image::RgbImage) -> u32 {
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return 0;
    }
    let c = *img.get_pixel(0, h - 1);
    let mut n = 0;
    for y in (0..h).rev() {
        if (0..w).all(|x| *img.get_pixel(x, y) == c) {
            n += 1;
        } else {
            break;
        }
    }
    n
}

/// Where a JPEG stream ends without its end-of-image marker (`FF D9`):
/// `Some(length)` for a truncated file, `None` for a complete one. Walks
/// the marker segments (so a thumbnail's markers inside APP1 are skipped)
/// and the entropy-coded data of each scan (`FF 00` is a stuffed byte,
/// `FF D0..D7` a restart marker).
pub fn jpeg_truncated_at(bytes: &[u8]) -> Option<usize> {
    let n = bytes.len();
    if n < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8 {
        return Some(n);
    }
    let mut i = 2;
    loop {
        // Fill bytes (FF FF ...) may precede a marker.
        while i < n && bytes[i] == 0xFF && i + 1 < n && bytes[i + 1] == 0xFF {
            i += 1;
        }
        if i + 1 >= n || bytes[i] != 0xFF {
            return Some(n);
        }
        let marker = bytes[i + 1];
        i += 2;
        match marker {
            0xD9 => return None,
            0x01 | 0xD0..=0xD7 => continue,
            _ => {}
        }
        if i + 1 >= n {
            return Some(n);
        }
        let len = u16::from_be_bytes([bytes[i], bytes[i + 1]]) as usize;
        if len < 2 || i + len > n {
            return Some(n);
        }
        i += len;
        if marker == 0xDA {
            // Entropy-coded data up to the next marker.
            loop {
                if i + 1 >= n {
                    return Some(n);
                }
                if bytes[i] == 0xFF && !matches!(bytes[i + 1], 0x00 | 0xD0..=0xD7 | 0xFF) {
                    break;
                }
                i += 1;
            }
        }
    }
}

/// Encode a photo as PNG (deterministic: fixed compression and filter).
/// `small` selects the slow best compression (for committed samples).
pub fn png_bytes(img: &image::RgbImage, small: bool) -> Result<Vec<u8>> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut bytes = Vec::new();
    let level = if small {
        CompressionType::Best
    } else {
        CompressionType::Fast
    };
    let enc = PngEncoder::new_with_quality(&mut bytes, level, FilterType::Adaptive);
    img.write_with_encoder(enc).map_err(|e| Error::Encode {
        what: "PNG".into(),
        reason: e.to_string(),
    })?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jpeg(img: &image::RgbImage) -> Vec<u8> {
        let mut b = Vec::new();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut b, 90)
            .encode_image(img)
            .unwrap();
        b
    }

    fn textured(w: u32, h: u32) -> image::RgbImage {
        image::RgbImage::from_fn(w, h, |x, y| {
            let v = ((x * 7 + y * 13) % 31) as u8 * 8;
            image::Rgb([v, v / 2 + 20, 255 - v])
        })
    }

    #[test]
    fn a_complete_jpeg_passes_and_a_truncated_one_is_found() {
        let b = jpeg(&textured(96, 64));
        assert_eq!(jpeg_truncated_at(&b), None);
        for keep in [0.3, 0.5, 0.9] {
            let cut = (b.len() as f64 * keep) as usize;
            assert_eq!(jpeg_truncated_at(&b[..cut]), Some(cut), "keep {keep}");
        }
        // Bytes after the end-of-image marker (a camera trailer) are allowed.
        let mut t = b.clone();
        t.extend_from_slice(b"trailer");
        assert_eq!(jpeg_truncated_at(&t), None);
    }

    #[test]
    fn a_flat_tail_of_rows_is_counted() {
        let mut img = textured(50, 100);
        assert_eq!(uniform_tail_rows(&img), 0);
        for y in 80..100 {
            for x in 0..50 {
                img.put_pixel(x, y, image::Rgb([128, 128, 128]));
            }
        }
        assert_eq!(uniform_tail_rows(&img), 20);
        assert!(uniform_tail_rows(&img) >= min_flat_tail_rows(100));
        // Two flat rows of 100 are below the limit.
        let mut img = textured(50, 100);
        for y in 98..100 {
            for x in 0..50 {
                img.put_pixel(x, y, image::Rgb([0, 0, 0]));
            }
        }
        assert!(uniform_tail_rows(&img) < min_flat_tail_rows(100));
    }
}
