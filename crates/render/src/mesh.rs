//! Vertex data: the unit cylinder and sphere every part is drawn from, and the ground as a
//! height field around the insect.

use bytemuck::{Pod, Zeroable};
use carausius_sim::Terrain;

/// A vertex: position and normal.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// Indexed triangles.
pub struct MeshData {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

/// Unit cylinder along +z (radius 1, z from 0 to 1) with caps.
pub fn cylinder(sides: u32) -> MeshData {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    let tau = std::f32::consts::TAU;
    for i in 0..=sides {
        let a = tau * i as f32 / sides as f32;
        let (s, c) = (libm::sinf(a), libm::cosf(a));
        vertices.push(Vertex {
            position: [c, s, 0.0],
            normal: [c, s, 0.0],
        });
        vertices.push(Vertex {
            position: [c, s, 1.0],
            normal: [c, s, 0.0],
        });
    }
    for i in 0..sides {
        let b = 2 * i;
        indices.extend_from_slice(&[b, b + 2, b + 1, b + 1, b + 2, b + 3]);
    }
    for (z, nz) in [(0.0, -1.0), (1.0, 1.0)] {
        let centre = vertices.len() as u32;
        vertices.push(Vertex {
            position: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for i in 0..=sides {
            let a = tau * i as f32 / sides as f32;
            vertices.push(Vertex {
                position: [libm::cosf(a), libm::sinf(a), z],
                normal: [0.0, 0.0, nz],
            });
        }
        for i in 0..sides {
            indices.extend_from_slice(&[centre, centre + 1 + i, centre + 2 + i]);
        }
    }
    MeshData { vertices, indices }
}

/// Unit cone along +z: base of radius 1 at z = 0, apex at z = 1 (arrowheads).
pub fn cone(sides: u32) -> MeshData {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    let tau = std::f32::consts::TAU;
    let slant = std::f32::consts::FRAC_1_SQRT_2;
    for i in 0..=sides {
        let a = tau * i as f32 / sides as f32;
        let (s, c) = (libm::sinf(a), libm::cosf(a));
        let normal = [c * slant, s * slant, slant];
        vertices.push(Vertex {
            position: [c, s, 0.0],
            normal,
        });
        vertices.push(Vertex {
            position: [0.0, 0.0, 1.0],
            normal,
        });
    }
    for i in 0..sides {
        let b = 2 * i;
        indices.extend_from_slice(&[b, b + 2, b + 1]);
    }
    let centre = vertices.len() as u32;
    vertices.push(Vertex {
        position: [0.0, 0.0, 0.0],
        normal: [0.0, 0.0, -1.0],
    });
    for i in 0..=sides {
        let a = tau * i as f32 / sides as f32;
        vertices.push(Vertex {
            position: [libm::cosf(a), libm::sinf(a), 0.0],
            normal: [0.0, 0.0, -1.0],
        });
    }
    for i in 0..sides {
        indices.extend_from_slice(&[centre, centre + 2 + i, centre + 1 + i]);
    }
    MeshData { vertices, indices }
}

/// Unit sphere, latitude–longitude.
pub fn sphere(rings: u32, segments: u32) -> MeshData {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for r in 0..=rings {
        let phi = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..=segments {
            let theta = std::f32::consts::TAU * s as f32 / segments as f32;
            let p = [
                libm::sinf(phi) * libm::cosf(theta),
                libm::sinf(phi) * libm::sinf(theta),
                libm::cosf(phi),
            ];
            vertices.push(Vertex {
                position: p,
                normal: p,
            });
        }
    }
    let w = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * w + s;
            indices.extend_from_slice(&[a, a + w, a + 1, a + 1, a + w, a + w + 1]);
        }
    }
    MeshData { vertices, indices }
}

/// Extent of the ground mesh around its centre, mm: wide enough across that the top view shows
/// ground, not sky, on both sides of the insect.
pub const GROUND_HALF_LENGTH: f32 = 160.0;
pub const GROUND_HALF_WIDTH: f32 = 200.0;

/// The ground from x = centre ± [`GROUND_HALF_LENGTH`] and y from `y.0` to `y.1` (mm) as a
/// height field: 1 mm along x, so box edges stay sharp, 4 mm across.
pub fn ground(terrain: &Terrain, centre_x: f32, y: (f32, f32)) -> MeshData {
    let (dx, dy) = (1.0f32, 4.0f32);
    let nx = (2.0 * GROUND_HALF_LENGTH / dx) as u32;
    let ny = ((y.1 - y.0).max(dy) / dy).ceil() as u32;
    let x0 = centre_x - GROUND_HALF_LENGTH;
    let y0 = y.0;
    let h = |x: f32, y: f32| terrain.height(x as f64, y as f64) as f32;
    let mut vertices = Vec::with_capacity(((nx + 1) * (ny + 1)) as usize);
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (x0 + dx * i as f32, y0 + dy * j as f32);
            let (gx, gy) = (
                (h(x + 0.5, y) - h(x - 0.5, y)) / 1.0,
                (h(x, y + 0.5) - h(x, y - 0.5)) / 1.0,
            );
            let n = glam::Vec3::new(-gx, -gy, 1.0).normalize();
            vertices.push(Vertex {
                position: [x, y, h(x, y)],
                normal: n.to_array(),
            });
        }
    }
    let w = nx + 1;
    let mut indices = Vec::with_capacity((nx * ny * 6) as usize);
    for j in 0..ny {
        for i in 0..nx {
            let a = j * w + i;
            indices.extend_from_slice(&[a, a + 1, a + w, a + 1, a + w + 1, a + w]);
        }
    }
    MeshData { vertices, indices }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_index_their_own_vertices() {
        for m in [
            cylinder(16),
            cone(12),
            sphere(10, 16),
            ground(&Terrain::Flat, 0.0, (-GROUND_HALF_WIDTH, GROUND_HALF_WIDTH)),
        ] {
            assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
            assert_eq!(m.indices.len() % 3, 0);
        }
    }

    #[test]
    fn the_ground_follows_the_terrain() {
        let t = Terrain::Obstacle {
            x0: 10.0,
            length: 20.0,
            height: 4.0,
        };
        let m = ground(&t, 0.0, (-GROUND_HALF_WIDTH, GROUND_HALF_WIDTH));
        let on_box = m.vertices.iter().filter(|v| v.position[2] == 4.0).count();
        assert!(on_box > 0);
        assert!(
            m.vertices
                .iter()
                .all(|v| v.position[2] == 0.0 || v.position[2] == 4.0)
        );
    }
}
