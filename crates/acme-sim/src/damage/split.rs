//! Separation and redefinition (thesis ch. 5): a body's connected components by union-find,
//! and the bodies they become.

use std::collections::HashMap;

use acme_core::{Body, EmbeddedSurface, MaterialBuilder, SpringTable, Springs, SurfacePatch};
use acme_core::{Particles, Vector};
use acme_shape::{Dim, Real};

use crate::SimError;

/// The connected components of a body's spring network.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    /// Number of components.
    pub count: usize,
    /// Component of each particle, numbered in the order of their lowest particle index (so
    /// particle 0 is in component 0).
    pub label: Vec<u32>,
}

/// The connected components of `body`'s particles joined by its springs: union-find with path
/// halving and union by size, one pass over the springs (near-linear; the thesis's chain
/// algorithm is a breadth-first search that gives the same sets).
#[must_use]
pub fn components(body: &Body) -> Components {
    let n = body.particle_count();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let mut size = vec![1u32; n];
    let find = |parent: &mut [u32], mut x: u32| -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    };
    for &[a, b] in &body.springs.ends {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            let (big, small) = if size[ra as usize] >= size[rb as usize] {
                (ra, rb)
            } else {
                (rb, ra)
            };
            parent[small as usize] = big;
            size[big as usize] += size[small as usize];
        }
    }
    let mut of_root = vec![u32::MAX; n];
    let mut label = vec![0u32; n];
    let mut count = 0u32;
    for p in 0..n as u32 {
        let r = find(&mut parent, p) as usize;
        if of_root[r] == u32::MAX {
            of_root[r] = count;
            count += 1;
        }
        label[p as usize] = of_root[r];
    }
    Components {
        count: count as usize,
        label,
    }
}

/// One component of a split body, as a body of its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The new body.
    pub body: Body,
    /// For each of its particles, the particle's index in the parent.
    pub parent_particles: Vec<u32>,
}

/// The bodies the components of `body` make (the thesis's redefinition), in component order.
///
/// Each piece keeps its particles (positions, velocities, masses, classes, sites, in the
/// parent's order) and the springs among them, so its mass, linear momentum and angular
/// momentum are exactly its particles' share of the parent's. It inherits the lattice (cell
/// size, origin, options) and the material; piece k is named `name/k` (from 1) and its
/// colour is a shade of the parent's ([`piece_color`]).
///
/// The embedded surface, if any, is shared out: a patch whose particles (its corners of
/// non-zero weight or gradient) all lie in one piece goes to that piece unchanged; a patch
/// whose corners lie in several goes to the piece that holds the largest share of its weight
/// and is tied again to that piece's lattice by the usual rules ([`Body::embed_surface`]).
/// Every axis-neighbour pair that the split separates gives each side a new patch on the
/// crack face (centroid at the cell face, area l², or l in 2D, normal toward the other
/// piece), so pieces meet each other through their crack faces as well.
///
/// # Errors
/// [`SimError::InvalidParameter`] when `components` is not one of this body's;
/// [`SimError::Core`] if a piece's surface cannot be tied (it always can for patches taken
/// from a valid body).
pub fn split_body(body: &Body, components: &Components) -> Result<Vec<Piece>, SimError> {
    let n = body.particle_count();
    if components.label.len() != n
        || components
            .label
            .iter()
            .any(|&c| c as usize >= components.count)
    {
        return Err(SimError::InvalidParameter {
            field: "components",
            reason: format!(
                "{} labels below {} for a body of {n} particles",
                components.label.len(),
                components.count
            ),
        });
    }
    let label = &components.label;
    let k = components.count;
    let mut local = vec![0u32; n];
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); k];
    for p in 0..n {
        let c = label[p] as usize;
        local[p] = members[c].len() as u32;
        members[c].push(p as u32);
    }
    for m in &members {
        if m.is_empty() {
            return Err(SimError::InvalidParameter {
                field: "components",
                reason: "a component has no particle".into(),
            });
        }
    }
    let mut springs: Vec<Springs> = vec![Springs::default(); k];
    let s = &body.springs;
    for (i, &[a, b]) in s.ends.iter().enumerate() {
        let c = label[a as usize] as usize;
        if label[b as usize] as usize != c {
            return Err(SimError::InvalidParameter {
                field: "components",
                reason: format!("spring {i} joins components {c} and {}", label[b as usize]),
            });
        }
        let sp = &mut springs[c];
        sp.ends.push([local[a as usize], local[b as usize]]);
        sp.rest_length.push(s.rest_length[i]);
        sp.stiffness.push(s.stiffness[i]);
    }
    let (whole, rebind) = share_surface(body, label, &local, k);
    let src = &body.particles;
    let mut pieces = Vec::with_capacity(k);
    for (c, ((ids, springs), (surface, rebind))) in members
        .into_iter()
        .zip(springs)
        .zip(whole.into_iter().zip(rebind))
        .enumerate()
    {
        let take = |v: &[Vector]| ids.iter().map(|&p| v[p as usize]).collect::<Vec<_>>();
        let particles = Particles {
            position: take(&src.position),
            velocity: take(&src.velocity),
            mass: ids.iter().map(|&p| src.mass[p as usize]).collect(),
            class: ids.iter().map(|&p| src.class[p as usize]).collect(),
            site: ids.iter().map(|&p| src.site[p as usize]).collect(),
        };
        let material = MaterialBuilder::from(body.material.clone())
            .color(piece_color(body.material.color(), c))
            .build()?;
        let spring_table = SpringTable::build(ids.len(), &springs.ends);
        let mut piece = Body {
            name: format!("{}/{}", body.name, c + 1),
            material,
            dim: body.dim,
            cell_size: body.cell_size,
            lattice_origin: body.lattice_origin,
            options: body.options,
            particles,
            springs,
            spring_table,
            surface: EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size),
        };
        let mut surface = surface;
        if !rebind.is_empty() {
            piece.embed_surface(&rebind)?;
            let tied = std::mem::replace(
                &mut piece.surface,
                EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size),
            );
            surface.reference.extend(tied.reference);
            surface.corners.extend(tied.corners);
            surface.weights.extend(tied.weights);
            surface.gradients.extend(tied.gradients);
            surface.binding.extend(tied.binding);
        }
        piece.surface = surface;
        pieces.push(Piece {
            body: piece,
            parent_particles: ids,
        });
    }
    Ok(pieces)
}

/// Per piece: the patches it takes unchanged (corners renumbered), and the reference patches
/// it must tie again (split patches and new crack faces).
fn share_surface(
    body: &Body,
    label: &[u32],
    local: &[u32],
    k: usize,
) -> (Vec<EmbeddedSurface>, Vec<Vec<SurfacePatch>>) {
    let src = &body.surface;
    let empty = || EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size);
    let mut whole: Vec<EmbeddedSurface> = (0..k).map(|_| empty()).collect();
    let mut rebind: Vec<Vec<SurfacePatch>> = vec![Vec::new(); k];
    if src.is_empty() {
        return (whole, rebind);
    }
    for i in 0..src.len() {
        let used: Vec<usize> = (0..8)
            .filter(|&j| src.weights[i][j] != 0.0 || src.gradients[i][j] != Vector::ZERO)
            .collect();
        let first = used.first().copied().unwrap_or(0);
        let c0 = label[src.corners[i][first] as usize];
        if used
            .iter()
            .all(|&j| label[src.corners[i][j] as usize] == c0)
        {
            let w = &mut whole[c0 as usize];
            let fallback = local[src.corners[i][first] as usize];
            let mut corners = [fallback; 8];
            for &j in &used {
                corners[j] = local[src.corners[i][j] as usize];
            }
            w.reference.push(src.reference[i]);
            w.corners.push(corners);
            w.weights.push(src.weights[i]);
            w.gradients.push(src.gradients[i]);
            w.binding.push(src.binding[i]);
        } else {
            // The largest share of weight; ties to the lowest component.
            let mut share: Vec<(u32, Real)> = Vec::new();
            for &j in &used {
                let c = label[src.corners[i][j] as usize];
                let w = src.weights[i][j].abs();
                match share.iter_mut().find(|(cc, _)| *cc == c) {
                    Some(e) => e.1 += w,
                    None => share.push((c, w)),
                }
            }
            share.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            rebind[share[0].0 as usize].push(src.reference[i]);
        }
    }
    // Crack faces between axis neighbours that now lie in different pieces.
    let sites: HashMap<[i32; 3], u32> = body
        .particles
        .site
        .iter()
        .enumerate()
        .map(|(p, &s)| (s, p as u32))
        .collect();
    let l = body.cell_size;
    let area = match body.dim {
        Dim::Two => l,
        Dim::Three => l * l,
    };
    for (p, &sp) in body.particles.site.iter().enumerate() {
        for axis in 0..body.dim.count() {
            for sign in [-1i32, 1] {
                let mut sq = sp;
                sq[axis] += sign;
                let Some(&q) = sites.get(&sq) else { continue };
                if label[q as usize] == label[p] {
                    continue;
                }
                let mut normal = Vector::ZERO;
                normal[axis] = sign as Real;
                rebind[label[p] as usize].push(SurfacePatch {
                    centroid: body.reference_position(p) + 0.5 * l * normal,
                    normal,
                    area,
                });
            }
        }
    }
    (whole, rebind)
}

/// The colour of piece `index` (from 0) of a body of colour `parent`: the first keeps it,
/// odd ones are lighter and even ones darker, by 18 % more every second piece (at most 70 %),
/// so neighbouring pieces tell apart in a picture.
#[must_use]
pub fn piece_color(parent: [u8; 3], index: usize) -> [u8; 3] {
    if index == 0 {
        return parent;
    }
    let t = (0.18 * index.div_ceil(2) as Real).min(0.7);
    parent.map(|c| {
        let c = c as Real;
        let v = if index % 2 == 1 {
            c + (255.0 - c) * t
        } else {
            c * (1.0 - t)
        };
        v.round() as u8
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use acme_core::statics::block_grid;
    use acme_core::{LatticeOptions, Material};

    fn block(dims: [usize; 3]) -> Body {
        let m = Material::builder("block")
            .color([100, 150, 200])
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        Body::from_grid(
            &block_grid(Dim::Three, dims, 0.01),
            &m,
            &LatticeOptions::modern(),
        )
        .unwrap()
    }

    /// The springs that cross the plane between x sites `cut − 1` and `cut`.
    fn crossing(body: &Body, cut: i32) -> Vec<u32> {
        let site = &body.particles.site;
        (0..body.spring_count() as u32)
            .filter(|&s| {
                let [a, b] = body.springs.ends[s as usize];
                let (xa, xb) = (site[a as usize][0], site[b as usize][0]);
                xa.min(xb) < cut && xa.max(xb) >= cut
            })
            .collect()
    }

    #[test]
    fn a_whole_body_is_one_component() {
        let b = block([3, 3, 3]);
        let c = components(&b);
        assert_eq!(c.count, 1);
        assert!(c.label.iter().all(|&l| l == 0));
    }

    #[test]
    fn a_cut_block_makes_two_pieces_that_keep_everything() {
        let mut b = block([5, 3, 2]);
        b.set_velocity(Vector::new(0.3, -0.1, 0.2), Vector::new(1.0, 2.0, -0.5))
            .unwrap();
        let cut = crossing(&b, 2);
        b.remove_springs(&cut).unwrap();
        b.reclassify_exposed();
        let c = components(&b);
        assert_eq!(c.count, 2);
        let pieces = split_body(&b, &c).unwrap();
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].body.name, "block/1");
        assert_eq!(pieces[1].body.name, "block/2");
        assert_eq!(pieces[0].body.material.color(), [100, 150, 200]);
        assert_ne!(pieces[1].body.material.color(), [100, 150, 200]);
        let count: usize = pieces.iter().map(|p| p.body.particle_count()).sum();
        assert_eq!(count, b.particle_count());
        let springs: usize = pieces.iter().map(|p| p.body.spring_count()).sum();
        assert_eq!(springs, b.spring_count());
        let mass: Real = pieces.iter().map(|p| p.body.total_mass()).sum();
        assert!((mass - b.total_mass()).abs() <= 1e-15 * mass);
        let p: Vector = pieces.iter().map(|p| p.body.momentum()).sum();
        assert!((p - b.momentum()).length() <= 1e-15 * b.momentum().length());
        let o = Vector::new(0.1, 0.2, 0.3);
        let l: Vector = pieces
            .iter()
            .map(|p| p.body.angular_momentum_about(o))
            .sum();
        let l0 = b.angular_momentum_about(o);
        assert!((l - l0).length() <= 1e-14 * l0.length());
        // The first piece is x < 2, the second x ≥ 2.
        assert!(pieces[0].body.particles.site.iter().all(|s| s[0] < 2));
        assert!(pieces[1].body.particles.site.iter().all(|s| s[0] >= 2));
        for piece in &pieces {
            assert_eq!(components(&piece.body).count, 1);
            assert_eq!(
                piece.body.spring_table,
                SpringTable::build(piece.body.particle_count(), &piece.body.springs.ends)
            );
        }
    }

    #[test]
    fn patches_follow_their_particles_and_crack_faces_appear() {
        use acme_shape::{RasterOptions, Solid, Sphere};
        let solid = Solid::from_shell(Sphere::new(Vector::ZERO, 0.05).unwrap());
        let grid = solid
            .rasterize(&RasterOptions {
                cells: 9,
                ..Default::default()
            })
            .unwrap();
        let m = Material::builder("ball")
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let mut b = Body::from_grid(&grid, &m, &LatticeOptions::modern()).unwrap();
        b.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
            .unwrap();
        let x_min = b.particles.site.iter().map(|s| s[0]).min().unwrap();
        let cut = crossing(&b, x_min + 4);
        b.remove_springs(&cut).unwrap();
        let c = components(&b);
        assert_eq!(c.count, 2);
        let pieces = split_body(&b, &c).unwrap();
        // Every original patch goes somewhere, plus crack faces on both sides.
        let patches: usize = pieces.iter().map(|p| p.body.surface.len()).sum();
        assert!(
            patches > b.surface.len(),
            "{patches} vs {}",
            b.surface.len()
        );
        let cut_area: Real = pieces
            .iter()
            .flat_map(|p| p.body.surface.reference.iter())
            .filter(|r| r.normal.x.abs() > 0.999 && r.normal.y == 0.0 && r.normal.z == 0.0)
            .map(|r| r.area)
            .sum();
        assert!(cut_area > 0.0);
        // A piece's patches move with it: its centroids in the current configuration equal
        // the parent's for the patches it took unchanged (here nothing has moved).
        for piece in &pieces {
            let cur = piece.body.surface.current_positions(&piece.body.particles);
            for (x, r) in cur.iter().zip(&piece.body.surface.reference) {
                assert!((*x - r.centroid).length() < 1e-12);
            }
        }
    }

    #[test]
    fn bad_components_are_rejected() {
        let b = block([2, 2, 2]);
        let c = Components {
            count: 2,
            label: vec![0, 1, 0, 1, 0, 1, 0, 1],
        };
        assert!(split_body(&b, &c).is_err());
        let c = Components {
            count: 1,
            label: vec![0; 3],
        };
        assert!(split_body(&b, &c).is_err());
    }

    #[test]
    fn shades() {
        assert_eq!(piece_color([100, 100, 100], 0), [100, 100, 100]);
        let light = piece_color([100, 100, 100], 1);
        let dark = piece_color([100, 100, 100], 2);
        assert!(light[0] > 100 && dark[0] < 100);
        // The shade is capped at 70 %: 200·0.3 = 60.
        assert_eq!(piece_color([200, 200, 200], 40), [60, 60, 60]);
    }
}
