//! Map images: a small exact PNM reader (P2, P3, P5, P6 with any maxval, 8 or 16 bit) and the
//! `image` crate for everything else (PNG grey, grey+alpha, RGB, RGBA, palette; PBM, PAM).

use super::FormatError;
use crate::limits::Budget;
use std::path::Path;

/// Colour channels of a [`MapImage`], interleaved in this order per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    /// One grey sample.
    Grey,
    /// Grey, alpha.
    GreyAlpha,
    /// Red, green, blue.
    Rgb,
    /// Red, green, blue, alpha.
    Rgba,
}

impl Channels {
    /// Samples per pixel (1 to 4).
    pub const fn count(self) -> usize {
        match self {
            Channels::Grey => 1,
            Channels::GreyAlpha => 2,
            Channels::Rgb => 3,
            Channels::Rgba => 4,
        }
    }

    /// Colour samples per pixel (1 or 3, alpha excluded).
    pub const fn colour_count(self) -> usize {
        match self {
            Channels::Grey | Channels::GreyAlpha => 1,
            Channels::Rgb | Channels::Rgba => 3,
        }
    }

    /// Whether the last sample of a pixel is alpha.
    pub const fn has_alpha(self) -> bool {
        matches!(self, Channels::GreyAlpha | Channels::Rgba)
    }
}

/// A decoded map image, exactly as stored: samples `0..=maxval`, rows top first.
///
/// `samples` holds `width * height * channels.count()` values, row-major from the **top-left**
/// pixel, channels interleaved. Brightness of a pixel is the mean of its colour samples divided
/// by `maxval` (as Nav2 averages R, G, B); alpha `< maxval` means not fully opaque.
///
/// ```
/// use fusionnav::io::{Channels, MapImage};
/// use std::path::Path;
/// let img = MapImage::decode(b"P2\n# two pixels\n2 1\n4\n0 3\n", Path::new("a.pgm")).unwrap();
/// assert_eq!((img.width, img.height, img.maxval, img.channels), (2, 1, 4, Channels::Grey));
/// assert_eq!(img.darkness(1), 0.25); // (4 - 3) / 4
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapImage {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Largest sample value (255 for 8-bit, 65535 for 16-bit PNG, the header's for PNM).
    pub maxval: u16,
    /// Channels per pixel.
    pub channels: Channels,
    /// Samples, row-major from the top-left, channels interleaved.
    pub samples: Vec<u16>,
}

impl MapImage {
    /// Number of pixels.
    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Whether `samples` has the length the size and channels require and `maxval` is not 0.
    pub fn is_consistent(&self) -> bool {
        self.maxval > 0
            && (self.width as u64 * self.height as u64)
                .checked_mul(self.channels.count() as u64)
                .is_some_and(|n| n == self.samples.len() as u64)
    }

    fn colour_sum(&self, pixel: usize) -> u64 {
        let k = self.channels.count();
        self.samples[pixel * k..pixel * k + self.channels.colour_count()]
            .iter()
            .map(|&s| s as u64)
            .sum()
    }

    /// Brightness of pixel `pixel` (index from the top-left) in 0..=1: mean colour / maxval.
    pub fn brightness(&self, pixel: usize) -> f64 {
        let den = (self.channels.colour_count() as u64 * self.maxval as u64) as f64;
        self.colour_sum(pixel) as f64 / den
    }

    /// Darkness `1 - brightness` of a pixel, computed as one exact ratio
    /// `(maxval - mean) / maxval` so that thresholds written as that ratio compare equal.
    pub fn darkness(&self, pixel: usize) -> f64 {
        let den = self.channels.colour_count() as u64 * self.maxval as u64;
        den.saturating_sub(self.colour_sum(pixel)) as f64 / den as f64
    }

    /// Whether a pixel is fully opaque (no alpha channel, or alpha == maxval).
    pub fn opaque(&self, pixel: usize) -> bool {
        let k = self.channels.count();
        !self.channels.has_alpha() || self.samples[pixel * k + k - 1] >= self.maxval
    }

    /// Decodes image bytes: PNM P2/P3/P5/P6 with the built-in reader, anything else through the
    /// `image` crate. `path` names the file in errors.
    pub fn decode(bytes: &[u8], path: &Path) -> Result<MapImage, FormatError> {
        Self::decode_within(bytes, path, &Budget::default())
    }

    /// [`decode`](Self::decode), refusing an image of more than `budget.max_cells` pixels
    /// (read from the header, before any pixel is decoded).
    pub fn decode_within(
        bytes: &[u8],
        path: &Path,
        budget: &Budget,
    ) -> Result<MapImage, FormatError> {
        let limit = |w: u64, h: u64| super::check_cells(budget, w, h, path);
        let bad = |message: String| FormatError::Image {
            path: path.to_path_buf(),
            message,
        };
        match bytes {
            [b'P', m @ (b'2' | b'3' | b'5' | b'6'), ..] => {
                if let Some((w, h)) = pnm_size(bytes) {
                    limit(w, h)?;
                }
                decode_pnm(bytes, *m).map_err(Refused::Bad)
            }
            _ => decode_other(bytes, limit),
        }
        .map_err(|e| match e {
            Refused::Bad(message) => bad(message),
            Refused::Limit(e) => e,
        })
    }

    /// Reads and decodes an image file.
    pub fn read(path: &Path) -> Result<MapImage, FormatError> {
        let budget = Budget::default();
        Self::decode_within(&super::read_bytes_within(path, &budget)?, path, &budget)
    }
}

/// Why a decoder stopped: malformed data, or a size over the budget.
enum Refused {
    Bad(String),
    Limit(FormatError),
}

impl From<String> for Refused {
    fn from(message: String) -> Self {
        Refused::Bad(message)
    }
}

impl From<&str> for Refused {
    fn from(message: &str) -> Self {
        Refused::Bad(message.to_string())
    }
}

/// Largest image accepted, in samples (keeps a hostile header from allocating gigabytes).
const MAX_SAMPLES: u64 = 1 << 30;

struct Header<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Header<'_> {
    /// Skips whitespace and `#` comments (to end of line).
    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while self
                    .bytes
                    .get(self.pos)
                    .is_some_and(|&c| c != b'\n' && c != b'\r')
                {
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next decimal number, or None at the end of the data.
    fn number(&mut self, what: &str) -> Result<Option<u64>, String> {
        self.skip_space();
        let start = self.pos;
        while self.bytes.get(self.pos).is_some_and(u8::is_ascii_digit) {
            self.pos += 1;
        }
        if start == self.pos {
            return match self.bytes.get(self.pos) {
                None => Ok(None),
                Some(&b) => Err(format!(
                    "{what}: expected a decimal number, found byte {b:#04x} at offset {start}"
                )),
            };
        }
        let digits = &self.bytes[start..self.pos];
        let mut v: u64 = 0;
        for &d in digits {
            v = v
                .checked_mul(10)
                .and_then(|v| v.checked_add((d - b'0') as u64))
                .ok_or_else(|| format!("{what}: number too large at offset {start}"))?;
        }
        Ok(Some(v))
    }

    fn required(&mut self, what: &str) -> Result<u64, String> {
        self.number(what)?
            .ok_or_else(|| format!("header ends before the {what}"))
    }
}

/// The width and height of a PNM header, when it has them.
fn pnm_size(bytes: &[u8]) -> Option<(u64, u64)> {
    let mut h = Header { bytes, pos: 2 };
    Some((h.required("width").ok()?, h.required("height").ok()?))
}

fn decode_pnm(bytes: &[u8], magic: u8) -> Result<MapImage, String> {
    let mut h = Header { bytes, pos: 2 };
    let width = h.required("width")?;
    let height = h.required("height")?;
    let maxval = h.required("maxval")?;
    if width == 0 || height == 0 || width > u32::MAX as u64 || height > u32::MAX as u64 {
        return Err(format!("image size {width} x {height} is not allowed"));
    }
    if maxval == 0 || maxval > 65535 {
        return Err(format!("maxval {maxval} is not in 1..=65535"));
    }
    let channels = if matches!(magic, b'2' | b'5') {
        Channels::Grey
    } else {
        Channels::Rgb
    };
    let n = width * height * channels.count() as u64;
    if n > MAX_SAMPLES {
        return Err(format!("image size {width} x {height} is too large"));
    }
    let n = n as usize;
    let mut samples = Vec::new();
    if matches!(magic, b'5' | b'6') {
        // Exactly one whitespace byte ends the header of a binary PNM.
        match bytes.get(h.pos) {
            Some(b) if b.is_ascii_whitespace() => h.pos += 1,
            Some(b) => {
                return Err(format!(
                    "expected whitespace after maxval, found byte {b:#04x}"
                ))
            }
            None => return Err("image data missing".into()),
        }
        let bps = if maxval > 255 { 2 } else { 1 };
        let data = &bytes[h.pos..];
        if data.len() < n * bps {
            return Err(format!(
                "image data ends after {} of {n} samples",
                data.len() / bps
            ));
        }
        samples.reserve_exact(n);
        if bps == 1 {
            samples.extend(data[..n].iter().map(|&b| b as u16));
        } else {
            samples.extend(
                data[..2 * n]
                    .chunks_exact(2)
                    .map(|c| u16::from_be_bytes([c[0], c[1]])),
            );
        }
    } else {
        while samples.len() < n {
            match h.number("sample")? {
                Some(v) if v <= maxval => samples.push(v as u16),
                Some(v) => return Err(format!("sample {v} exceeds maxval {maxval}")),
                None => {
                    return Err(format!(
                        "image data ends after {} of {n} samples",
                        samples.len()
                    ))
                }
            }
        }
    }
    if let Some((i, v)) = samples.iter().enumerate().find(|(_, &v)| v as u64 > maxval) {
        return Err(format!("sample {v} (number {i}) exceeds maxval {maxval}"));
    }
    Ok(MapImage {
        width: width as u32,
        height: height as u32,
        maxval: maxval as u16,
        channels,
        samples,
    })
}

fn decode_other(
    bytes: &[u8],
    limit: impl Fn(u64, u64) -> Result<(), FormatError>,
) -> Result<MapImage, Refused> {
    use image::{DynamicImage as D, ImageDecoder as _};
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        return Err("unknown image format (expected PGM or PNG)".into());
    }
    // The image crate's default limits (512 MiB of decoded pixels) apply too.
    reader.limits(image::Limits::default());
    let decoder = reader.into_decoder().map_err(|e| e.to_string())?;
    let (w, h) = decoder.dimensions();
    limit(w as u64, h as u64).map_err(Refused::Limit)?;
    let img = D::from_decoder(decoder).map_err(|e| e.to_string())?;
    let (width, height) = (img.width(), img.height());
    let wide = |v: &[u8]| v.iter().map(|&b| b as u16).collect::<Vec<u16>>();
    let (maxval, channels, samples) = match img {
        D::ImageLuma8(b) => (255, Channels::Grey, wide(b.as_raw())),
        D::ImageLumaA8(b) => (255, Channels::GreyAlpha, wide(b.as_raw())),
        D::ImageRgb8(b) => (255, Channels::Rgb, wide(b.as_raw())),
        D::ImageRgba8(b) => (255, Channels::Rgba, wide(b.as_raw())),
        D::ImageLuma16(b) => (65535, Channels::Grey, b.into_raw()),
        D::ImageLumaA16(b) => (65535, Channels::GreyAlpha, b.into_raw()),
        D::ImageRgb16(b) => (65535, Channels::Rgb, b.into_raw()),
        D::ImageRgba16(b) => (65535, Channels::Rgba, b.into_raw()),
        other => {
            return Err(format!(
                "unsupported pixel type {:?} (expected 8- or 16-bit integer samples)",
                other.color()
            )
            .into())
        }
    };
    let img = MapImage {
        width,
        height,
        maxval,
        channels,
        samples,
    };
    if width == 0 || height == 0 || !img.is_consistent() {
        return Err(format!("image size {width} x {height} is not allowed").into());
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pnm_headers_and_data() {
        let p = Path::new("t.pgm");
        let img = MapImage::decode(b"P5 #c\n2 #d\n1\n65535\n\x00\x01\xff\xff", p).unwrap();
        assert_eq!((img.maxval, img.samples.clone()), (65535, vec![1, 65535]));
        let img = MapImage::decode(b"P3\n1 1 10\n1 2 3\n", p).unwrap();
        assert_eq!(img.channels, Channels::Rgb);
        assert_eq!(img.brightness(0), 0.2);
        for bad in [
            &b"P5\n2 1\n255\n\x00"[..],
            b"P2\n2 1\n3\n1 4\n",
            b"P2\n2 1\n0\n0 0\n",
            b"P5\n0 1\n255\n",
            b"P2 2",
            b"nothing",
        ] {
            assert!(matches!(
                MapImage::decode(bad, p),
                Err(FormatError::Image { .. })
            ));
        }
        // Over the cell budget: refused from the header, naming the limit.
        assert!(matches!(
            MapImage::decode(b"P5\n99999 99999\n255\n", p),
            Err(FormatError::Limit { .. })
        ));
    }
}
