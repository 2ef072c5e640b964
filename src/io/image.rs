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
    Ok(img.to_rgb8())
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
