//! Sample sets from fuzz bytes, shared by the targets: coordinates decoded so that the hard cases
//! are common (subnormals and tiny values, lattice points, 0, ½ and 1, points a few ulps apart).

use jaggies::Point;

/// A coordinate in [0, 1] from a mode byte and eight value bytes; `previous` is the last one made.
pub fn coordinate(mode: u8, bits: u64, previous: f64) -> f64 {
    let v = match mode % 8 {
        // Any double of the pixel (most bit patterns are not: fold them in).
        0 => {
            let x = f64::from_bits(bits);
            if x.is_finite() && (0.0..=1.0).contains(&x) {
                x
            } else {
                (bits >> 11) as f64 / (1u64 << 53) as f64
            }
        }
        // Subnormals.
        1 => f64::from_bits(bits & ((1 << 52) - 1)),
        // Tiny normals, down to 2^-1022.
        2 => f64::from_bits((bits & ((1 << 52) - 1)) | ((bits >> 52) % 200 + 1) << 52),
        // Lattice points.
        3 => (bits % 13) as f64 / 12.0,
        // The pixel's edges and centre.
        4 => [0.0, 0.5, 1.0][(bits % 3) as usize],
        // A few ulps from the previous coordinate.
        5 => {
            let mut x = previous;
            for _ in 0..bits % 4 {
                x = if bits & 4 == 0 { x.next_up() } else { x.next_down() };
            }
            x
        }
        // Uniform.
        _ => (bits >> 11) as f64 / (1u64 << 53) as f64,
    };
    v.clamp(0.0, 1.0) + 0.0
}

/// Up to `most` points from `data`, nine bytes a coordinate (a mode byte, then eight value bytes).
pub fn points(data: &[u8], most: usize) -> Vec<Point> {
    let mut coordinates = Vec::new();
    let mut previous = 0.5;
    for chunk in data.chunks_exact(9).take(2 * most) {
        let bits = u64::from_le_bytes(chunk[1..9].try_into().unwrap());
        previous = coordinate(chunk[0], bits, previous);
        coordinates.push(previous);
    }
    coordinates.chunks_exact(2).map(|c| Point::new(c[0], c[1])).collect()
}
