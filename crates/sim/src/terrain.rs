//! Terrain: the ground under the insect as a height field z = g(x, y) in world coordinates.
//!
//! The paper's insect walks on a horizontal plane, over an obstacle (Fig. 5) and, through the
//! unrectified descent of its swing legs, into holes (Fig. 2). Rough ground is a seeded,
//! smooth value noise. Positions are world mm; x = 0 is where the body's origin starts.

use serde::{Deserialize, Serialize};

use crate::rng::mix;

/// The kind of ground, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "TerrainJson"
)]
pub enum Terrain {
    /// The horizontal plane z = 0.
    #[default]
    Flat,
    /// A box across the whole path from `x0` to `x0 + length`, `height` mm high (Fig. 5).
    Obstacle { x0: f64, length: f64, height: f64 },
    /// A trench across the whole path from `x0` to `x0 + length`, `depth` mm deep.
    Hole { x0: f64, length: f64, depth: f64 },
    /// Smooth random ground: value noise on a square lattice of spacing `wavelength` mm, heights
    /// within ±`amplitude` mm, from `seed`.
    Rough {
        amplitude: f64,
        #[serde(default = "default_wavelength")]
        wavelength: f64,
        #[serde(default)]
        seed: u64,
    },
}

fn default_wavelength() -> f64 {
    12.0
}

/// The form [`Terrain`] is read from (see [`crate::tagged`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TerrainJson {
    kind: TerrainKind,
    x0: Option<f64>,
    length: Option<f64>,
    height: Option<f64>,
    depth: Option<f64>,
    amplitude: Option<f64>,
    wavelength: Option<f64>,
    seed: Option<u64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum TerrainKind {
    Flat,
    Obstacle,
    Hole,
    Rough,
}

impl TryFrom<TerrainJson> for Terrain {
    type Error = String;

    fn try_from(j: TerrainJson) -> Result<Terrain, String> {
        use crate::tagged::{need, only};
        let given = [
            ("x0", j.x0.is_some()),
            ("length", j.length.is_some()),
            ("height", j.height.is_some()),
            ("depth", j.depth.is_some()),
            ("amplitude", j.amplitude.is_some()),
            ("wavelength", j.wavelength.is_some()),
            ("seed", j.seed.is_some()),
        ];
        Ok(match j.kind {
            TerrainKind::Flat => {
                only("flat", &[], &given)?;
                Terrain::Flat
            }
            TerrainKind::Obstacle => {
                let k = "obstacle";
                only(k, &["x0", "length", "height"], &given)?;
                Terrain::Obstacle {
                    x0: need(k, "x0", j.x0)?,
                    length: need(k, "length", j.length)?,
                    height: need(k, "height", j.height)?,
                }
            }
            TerrainKind::Hole => {
                let k = "hole";
                only(k, &["x0", "length", "depth"], &given)?;
                Terrain::Hole {
                    x0: need(k, "x0", j.x0)?,
                    length: need(k, "length", j.length)?,
                    depth: need(k, "depth", j.depth)?,
                }
            }
            TerrainKind::Rough => {
                let k = "rough";
                only(k, &["amplitude", "wavelength", "seed"], &given)?;
                Terrain::Rough {
                    amplitude: need(k, "amplitude", j.amplitude)?,
                    wavelength: j.wavelength.unwrap_or_else(default_wavelength),
                    seed: j.seed.unwrap_or_default(),
                }
            }
        })
    }
}

/// Limits that keep the terrain walkable by an insect of this size; `Scenario::validate`
/// enforces them.
pub const MAX_STEP_HEIGHT: f64 = 6.0;
pub const MAX_HOLE_DEPTH: f64 = 3.0;
pub const MAX_ROUGH_AMPLITUDE: f64 = 2.5;

impl Terrain {
    /// Ground height at world (x, y).
    #[inline]
    pub fn height(&self, x: f64, y: f64) -> f64 {
        match *self {
            Terrain::Flat => 0.0,
            Terrain::Obstacle { x0, length, height } => {
                if x >= x0 && x <= x0 + length {
                    height
                } else {
                    0.0
                }
            }
            Terrain::Hole { x0, length, depth } => {
                if x > x0 && x < x0 + length {
                    -depth
                } else {
                    0.0
                }
            }
            Terrain::Rough {
                amplitude,
                wavelength,
                seed,
            } => amplitude * value_noise(x / wavelength, y / wavelength, seed),
        }
    }

    /// True for boxes and trenches: level between their edges, where the height jumps.
    pub fn has_edges(&self) -> bool {
        matches!(self, Terrain::Obstacle { .. } | Terrain::Hole { .. })
    }

    /// World x of the edges where the height jumps (box and trench walls).
    pub fn edges(&self) -> [Option<f64>; 2] {
        match *self {
            Terrain::Obstacle { x0, length, .. } | Terrain::Hole { x0, length, .. } => {
                [Some(x0), Some(x0 + length)]
            }
            _ => [None, None],
        }
    }

    /// A short name for captions and file names.
    pub fn name(&self) -> &'static str {
        match self {
            Terrain::Flat => "flat",
            Terrain::Obstacle { .. } => "obstacle",
            Terrain::Hole { .. } => "hole",
            Terrain::Rough { .. } => "rough",
        }
    }
}

/// The short text form used by links and the CLI: `flat`, `obstacle:X0:LENGTH:HEIGHT`,
/// `hole:X0:LENGTH:DEPTH`, `rough:AMPLITUDE:WAVELENGTH:SEED` (mm; numbers written exactly).
impl std::fmt::Display for Terrain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Terrain::Flat => f.write_str("flat"),
            Terrain::Obstacle { x0, length, height } => {
                write!(f, "obstacle:{x0}:{length}:{height}")
            }
            Terrain::Hole { x0, length, depth } => write!(f, "hole:{x0}:{length}:{depth}"),
            Terrain::Rough {
                amplitude,
                wavelength,
                seed,
            } => write!(f, "rough:{amplitude}:{wavelength}:{seed}"),
        }
    }
}

/// Reads the text form of [`Display`](std::fmt::Display); `rough:AMPLITUDE[:WAVELENGTH[:SEED]]`
/// defaults to a 12 mm wavelength and seed 0. Ranges are checked by
/// [`crate::scenario::check_terrain`].
impl std::str::FromStr for Terrain {
    type Err = String;

    fn from_str(v: &str) -> Result<Terrain, String> {
        let form = "terrain must be flat, obstacle:X0:LENGTH:HEIGHT, hole:X0:LENGTH:DEPTH or rough:AMPLITUDE[:WAVELENGTH[:SEED]]";
        let mut parts = v.trim().split(':');
        let kind = parts.next().unwrap_or_default();
        let rest: Vec<&str> = parts.collect();
        let n = |i: usize| -> Result<f64, String> {
            rest.get(i)
                .and_then(|x| x.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| form.to_string())
        };
        Ok(match (kind, rest.len()) {
            ("flat", 0) => Terrain::Flat,
            ("obstacle", 3) => Terrain::Obstacle {
                x0: n(0)?,
                length: n(1)?,
                height: n(2)?,
            },
            ("hole", 3) => Terrain::Hole {
                x0: n(0)?,
                length: n(1)?,
                depth: n(2)?,
            },
            ("rough", 1..=3) => Terrain::Rough {
                amplitude: n(0)?,
                wavelength: if rest.len() > 1 { n(1)? } else { 12.0 },
                seed: match rest.get(2) {
                    Some(x) => x.trim().parse().map_err(|_| form.to_string())?,
                    None => 0,
                },
            },
            _ => return Err(form.into()),
        })
    }
}

/// The largest whole number not above `x`: exact, so the same bits from every implementation.
/// In WebAssembly `f64::floor` is one instruction where `libm`'s is software; natively `libm`'s
/// is inlined where `f64::floor` calls the C library's (x86-64 without SSE 4.1).
#[inline(always)]
fn floor(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        f64::floor(x)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        libm::floor(x)
    }
}

/// Value noise in [−1, 1]: a hashed random value at each lattice point, blended with a
/// smoothstep so that the surface and its slope are continuous.
fn value_noise(x: f64, y: f64, seed: u64) -> f64 {
    let (ix, iy) = (floor(x), floor(y));
    let (fx, fy) = (x - ix, y - iy);
    let lattice = |i: f64, j: f64| {
        let h = mix(seed ^ mix((i as i64 as u64) ^ mix(j as i64 as u64)));
        (h >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    };
    let smooth = |t: f64| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (smooth(fx), smooth(fy));
    let a = lattice(ix, iy) + (lattice(ix + 1.0, iy) - lattice(ix, iy)) * sx;
    let b = lattice(ix, iy + 1.0) + (lattice(ix + 1.0, iy + 1.0) - lattice(ix, iy + 1.0)) * sx;
    a + (b - a) * sy
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The floor used by the noise gives the bits of `libm`'s and the standard one's, on the
    /// target the test runs on (natively and in wasm).
    #[test]
    fn floor_agrees_with_libm_and_std() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -4503599627370497.0,
            -2.5,
            -1.0,
            -0.5,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            0.999_999_999_999_999_9,
            1.0,
            2.5,
            4503599627370497.0,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for x in values {
            let bits = |v: f64| if v.is_nan() { u64::MAX } else { v.to_bits() };
            assert_eq!(bits(floor(x)), bits(libm::floor(x)), "floor({x})");
            assert_eq!(bits(floor(x)), bits(f64::floor(x)), "floor({x})");
        }
    }

    #[test]
    fn every_kind_round_trips_through_json_and_takes_only_its_fields() {
        let all = [
            Terrain::Flat,
            Terrain::Obstacle {
                x0: 10.0,
                length: 20.0,
                height: 4.0,
            },
            Terrain::Hole {
                x0: 30.0,
                length: 15.0,
                depth: 8.0,
            },
            Terrain::Rough {
                amplitude: 1.5,
                wavelength: 9.0,
                seed: 7,
            },
        ];
        for t in &all {
            let json = serde_json::to_string(t).unwrap();
            assert_eq!(
                &serde_json::from_str::<Terrain>(&json).unwrap(),
                t,
                "{json}"
            );
        }
        let rough: Terrain = serde_json::from_str(r#"{"kind":"rough","amplitude":2}"#).unwrap();
        assert_eq!(
            rough,
            Terrain::Rough {
                amplitude: 2.0,
                wavelength: 12.0,
                seed: 0
            }
        );
        for (bad, says) in [
            (r#"{"kind":"flat","x0":1}"#, "no field `x0`"),
            (
                r#"{"kind":"hole","x0":1,"length":2,"height":3}"#,
                "no field `height`",
            ),
            (
                r#"{"kind":"obstacle","x0":1,"length":2,"depth":3}"#,
                "no field `depth`",
            ),
            (r#"{"kind":"rough","amplitude":1,"x0":1}"#, "no field `x0`"),
            (
                r#"{"kind":"hole","x0":1,"length":2}"#,
                "missing field `depth`",
            ),
            (r#"{"kind":"flat","slope":1}"#, "unknown field `slope`"),
            (r#"{"kind":"ramp"}"#, "unknown variant `ramp`"),
            (r#"{"x0":1}"#, "missing field `kind`"),
        ] {
            let e = serde_json::from_str::<Terrain>(bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn obstacle_and_hole_have_their_shape() {
        let o = Terrain::Obstacle {
            x0: 10.0,
            length: 20.0,
            height: 4.0,
        };
        assert_eq!(o.height(5.0, 0.0), 0.0);
        assert_eq!(o.height(15.0, 3.0), 4.0);
        let h = Terrain::Hole {
            x0: 10.0,
            length: 5.0,
            depth: 3.0,
        };
        assert_eq!(h.height(12.0, 0.0), -3.0);
        assert_eq!(h.height(16.0, 0.0), 0.0);
    }

    #[test]
    fn the_text_form_round_trips() {
        for t in [
            Terrain::Flat,
            Terrain::Obstacle {
                x0: 60.0,
                length: 20.0,
                height: 4.0,
            },
            Terrain::Hole {
                x0: -3.5,
                length: 0.5,
                depth: 1e-3,
            },
            Terrain::Rough {
                amplitude: 2.0,
                wavelength: 6.25,
                seed: u64::MAX,
            },
        ] {
            assert_eq!(t.to_string().parse::<Terrain>(), Ok(t.clone()));
        }
        assert!("lava".parse::<Terrain>().is_err());
        assert!("obstacle:1:2".parse::<Terrain>().is_err());
    }

    #[test]
    fn rough_ground_is_bounded_seeded_and_continuous() {
        let r = Terrain::Rough {
            amplitude: 2.0,
            wavelength: 12.0,
            seed: 3,
        };
        let mut prev = r.height(-100.0, 4.0);
        let mut x = -100.0;
        while x < 100.0 {
            x += 0.05;
            let z = r.height(x, 4.0);
            assert!(z.abs() <= 2.0);
            assert!((z - prev).abs() < 0.05, "jump at x = {x}");
            prev = z;
        }
        let other = Terrain::Rough {
            amplitude: 2.0,
            wavelength: 12.0,
            seed: 4,
        };
        assert_ne!(r.height(5.5, 5.5), other.height(5.5, 5.5));
    }
}
