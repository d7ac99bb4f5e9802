//! Deck fixtures shared by the integration tests (`mod common;`).

/// GENB FILE text for free cubes of half-size `h` at the given centroids (cube.lib topology).
pub fn cubes(h: f64, at: &[(f64, f64, f64)]) -> String {
    let mut s = format!("GENB\nFILE\n{}\n", at.len());
    for &(x, y, z) in at {
        s += "2 0 8 -1 6 0\n";
        s += &format!("{x} {y} {z}\n");
        for (sx, sy, sz) in [
            (-1, -1, -1),
            (1, -1, -1),
            (1, 1, -1),
            (-1, 1, -1),
            (-1, -1, 1),
            (1, -1, 1),
            (1, 1, 1),
            (-1, 1, 1),
        ] {
            s += &format!("{} {} {}\n", sx as f64 * h, sy as f64 * h, sz as f64 * h);
        }
        s += "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";
        s += "3 1 3 4\n3 0 2 5\n3 1 3 6\n3 0 2 7\n3 0 5 7\n3 1 4 6\n3 2 5 7\n3 3 4 6\n";
    }
    s
}
