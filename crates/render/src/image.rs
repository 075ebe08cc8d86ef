//! Images of linear radiance, and their output: 8-bit sRGB PNG, linear float OpenEXR, and enlarged
//! crops.

/// Linear RGB radiance per pixel, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width × height` linear RGB values, row by row from the top.
    pub pixels: Vec<[f32; 3]>,
}

/// The sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to `[0, 1]`.
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

impl Image {
    /// A black image.
    pub fn new(width: usize, height: usize) -> Image {
        Image { width, height, pixels: vec![[0.0; 3]; width * height] }
    }

    /// Pixel `(i, j)`: column `i`, row `j` from the top.
    pub fn get(&self, i: usize, j: usize) -> [f32; 3] {
        self.pixels[j * self.width + i]
    }

    /// 8-bit sRGB bytes (rounded to nearest).
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| p.map(|v| (linear_to_srgb(v) * 255.0).round() as u8)).collect()
    }

    /// 8-bit sRGB PNG bytes (tagged sRGB).
    pub fn to_png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            let mut writer = encoder.write_header().expect("writing to memory");
            writer.write_image_data(&self.to_srgb8()).expect("writing to memory");
        }
        out
    }

    /// OpenEXR bytes: linear 32-bit float RGB, scanlines, no compression.
    pub fn to_exr(&self) -> Vec<u8> {
        use exr::prelude::*;
        let pixels = SpecificChannels::rgb(|position: Vec2<usize>| {
            let p = self.get(position.x(), position.y());
            (p[0], p[1], p[2])
        });
        let layer =
            Layer::new((self.width, self.height), LayerAttributes::named("jaggies"), Encoding::UNCOMPRESSED, pixels);
        let mut bytes = std::io::Cursor::new(Vec::new());
        exr::prelude::Image::from_layer(layer).write().to_buffered(&mut bytes).expect("writing to memory");
        bytes.into_inner()
    }

    /// The rectangle `[x, x+w) × [y, y+h)` (clipped to the image), each pixel enlarged to
    /// `zoom × zoom` (nearest neighbour).
    pub fn crop_zoom(&self, x: usize, y: usize, w: usize, h: usize, zoom: usize) -> Image {
        let (w, h) = (w.min(self.width.saturating_sub(x)), h.min(self.height.saturating_sub(y)));
        let mut out = Image::new(w * zoom, h * zoom);
        for j in 0..h * zoom {
            for i in 0..w * zoom {
                out.pixels[j * w * zoom + i] = self.get(x + i / zoom, y + j / zoom);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_known_values() {
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        // Middle grey: linear 0.2140 is sRGB 0.5 (the standard's curve).
        assert!((linear_to_srgb(0.214_041) - 0.5).abs() < 1e-4);
        assert_eq!(linear_to_srgb(2.0), linear_to_srgb(1.0));
    }

    #[test]
    fn exr_output_reads_back() {
        let mut image = Image::new(3, 2);
        image.pixels[4] = [0.25, 1.5, 0.0];
        let bytes = image.to_exr();
        let path = std::env::temp_dir().join(format!("jaggies-exr-{}.exr", std::process::id()));
        std::fs::write(&path, &bytes).unwrap();
        let decoded = exr::prelude::read_first_rgba_layer_from_file(
            &path,
            |resolution, _| vec![[0f32; 3]; resolution.width() * resolution.height()],
            |pixels, position, (r, g, b, _a): (f32, f32, f32, f32)| pixels[position.y() * 3 + position.x()] = [r, g, b],
        )
        .unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(decoded.layer_data.channel_data.pixels[4], [0.25, 1.5, 0.0]);
    }

    #[test]
    fn crops_enlarge_by_nearest_neighbour() {
        let mut image = Image::new(4, 4);
        image.pixels[4 + 2] = [1.0, 0.0, 0.0]; // row 1, column 2
        let z = image.crop_zoom(2, 1, 2, 2, 3);
        assert_eq!((z.width, z.height), (6, 6));
        assert_eq!(z.get(0, 0), [1.0, 0.0, 0.0]);
        assert_eq!(z.get(2, 2), [1.0, 0.0, 0.0]);
        assert_eq!(z.get(3, 0), [0.0, 0.0, 0.0]);
    }
}
