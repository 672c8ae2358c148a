//! The boundary of a set of grid cells traced on the cells' edges, as simple polygons that GEOS,
//! shapely and QGIS accept (OGC Simple Features 1.2.1, 6.1.11; RFC 7946, 3.1.6).
//!
//! A cell is in the set or not (a burnt mask). The region is the union of the closed cells in the
//! set; its polygons are traced on the lattice of cell corners, so the area they enclose is the
//! number of cells times the cell area, exactly.
//!
//! **Connectivity (the choice).** Each polygon is one 4-connected component of the set: cells
//! that share an edge belong to one polygon, cells that touch only at a corner belong to two
//! polygons of the MultiPolygon, which may touch at that point (OGC 6.1.14: the boundaries of a
//! MultiPolygon's elements may touch at finitely many points). The interior of a polygon is then
//! connected, as OGC requires.
//!
//! **Saddle corners.** At a corner where two diagonal cells are in the set and the other two are
//! not, the boundary has two ways through. If the two cells belong to different polygons the
//! boundary hugs each cell (turns left, set on the left): two rings of two polygons touch there.
//! If they belong to the same polygon (joined elsewhere), the boundary hugs each cell *outside*
//! the set (turns right): the rings through that corner are then the shell and a hole, or two
//! holes, touching at one point (valid), never one ring touching itself (OGC forbids that: GEOS's
//! "Ring Self-intersection"). The two outside cells are separated by the loop through the joining
//! path, so they border different rings, and every ring passes each corner at most once: every
//! ring is simple.
//!
//! **Orientation.** Every edge is traced with the set on its left, so shells run
//! counter-clockwise and holes clockwise (RFC 7946's right-hand rule) by construction, x east and
//! y north. Points where a ring goes straight on are dropped, except that no edge is made longer
//! than `max_edge_cells` cells (so that a straight edge in the plane stays straight when its ends
//! are mapped to longitude and latitude).

/// A closed ring of lattice corners `(i, j)` (corner `(i, j)` is the south-west corner of cell
/// `(i, j)`), first point repeated at the end.
pub type LatticeRing = Vec<(i64, i64)>;

/// One polygon of a cell set: its shell (counter-clockwise) and its holes (clockwise).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellPolygon {
    /// The outer boundary, counter-clockwise.
    pub shell: LatticeRing,
    /// The boundaries of the cells outside the set that the polygon encloses, clockwise.
    pub holes: Vec<LatticeRing>,
}

/// Label of cells outside the set.
const NONE: u32 = u32::MAX;

/// 4-connected components of `mask` (`ncols * nrows`, south row first): a label per cell
/// (`u32::MAX` outside the set), numbered in the order of their first cell, row by row.
pub fn components_4(mask: &[bool], ncols: usize, nrows: usize) -> (Vec<u32>, u32) {
    let mut label = vec![NONE; mask.len()];
    let mut n = 0u32;
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || label[start] != NONE {
            continue;
        }
        label[start] = n;
        stack.push(start);
        while let Some(k) = stack.pop() {
            let (i, j) = (k % ncols, k / ncols);
            let mut visit = |m: usize| {
                if mask[m] && label[m] == NONE {
                    label[m] = n;
                    stack.push(m);
                }
            };
            if i > 0 {
                visit(k - 1);
            }
            if i + 1 < ncols {
                visit(k + 1);
            }
            if j > 0 {
                visit(k - ncols);
            }
            if j + 1 < nrows {
                visit(k + ncols);
            }
        }
        n += 1;
    }
    (label, n)
}

/// Directions along the lattice, counter-clockwise from east; `d + 1` turns left.
const STEP: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// One boundary edge: a unit step from a corner with its cell (in the set) on the left.
#[derive(Clone, Copy)]
struct Edge {
    from: (i64, i64),
    dir: u8,
    cell: usize,
}

/// The polygons of the cells in `mask` (`ncols * nrows`, south row first), one per 4-connected
/// component in the order of [`components_4`], traced on the cell edges (see the module's notes).
/// `max_edge_cells` (at least 1) caps the length of an edge.
pub fn cell_polygons(
    mask: &[bool],
    ncols: usize,
    nrows: usize,
    max_edge_cells: usize,
) -> Vec<CellPolygon> {
    assert_eq!(mask.len(), ncols * nrows, "mask of {ncols} x {nrows} cells");
    let max_run = max_edge_cells.max(1);
    let (label, n) = components_4(mask, ncols, nrows);
    let inside = |i: i64, j: i64| {
        i >= 0
            && j >= 0
            && (i as usize) < ncols
            && (j as usize) < nrows
            && mask[j as usize * ncols + i as usize]
    };
    // The edges of every cell in the set whose neighbour is not, indexed by their start corner
    // (at most two start at a corner: two at a saddle).
    let ncorner_cols = ncols + 1;
    let mut edges: Vec<Edge> = Vec::new();
    let mut at_corner: Vec<[u32; 2]> = vec![[u32::MAX; 2]; ncorner_cols * (nrows + 1)];
    let corner_index = |(i, j): (i64, i64)| j as usize * ncorner_cols + i as usize;
    for (k, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
        let (i, j) = ((k % ncols) as i64, (k / ncols) as i64);
        // South side eastward, east side northward, north side westward, west side southward.
        let sides = [
            ((i, j - 1), (i, j), 0u8),
            ((i + 1, j), (i + 1, j), 1),
            ((i, j + 1), (i + 1, j + 1), 2),
            ((i - 1, j), (i, j + 1), 3),
        ];
        for (nb, from, dir) in sides {
            if !inside(nb.0, nb.1) {
                let slot = &mut at_corner[corner_index(from)];
                let e = edges.len() as u32;
                if slot[0] == u32::MAX {
                    slot[0] = e;
                } else {
                    slot[1] = e;
                }
                edges.push(Edge { from, dir, cell: k });
            }
        }
    }
    // The label of the cell at (i, j), NONE outside the set or the grid.
    let label_at = |i: i64, j: i64| {
        if inside(i, j) {
            label[j as usize * ncols + i as usize]
        } else {
            NONE
        }
    };
    let mut used = vec![false; edges.len()];
    let mut shells: Vec<Option<LatticeRing>> = vec![None; n as usize];
    let mut holes: Vec<Vec<LatticeRing>> = vec![Vec::new(); n as usize];
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        // Follow the boundary: unit corners and the direction leaving each.
        let mut path: Vec<((i64, i64), u8)> = Vec::new();
        let mut e = start;
        loop {
            used[e] = true;
            let Edge { from, dir, .. } = edges[e];
            path.push((from, dir));
            let (dx, dy) = STEP[dir as usize];
            let to = (from.0 + dx, from.1 + dy);
            let slot = at_corner[corner_index(to)];
            let next = if slot[1] == u32::MAX {
                slot[0]
            } else {
                // A saddle: the cells south-west and north-east of `to`, or the other two.
                let (x, y) = to;
                let (a, b) = if inside(x - 1, y - 1) {
                    (label_at(x - 1, y - 1), label_at(x, y))
                } else {
                    (label_at(x, y - 1), label_at(x - 1, y))
                };
                let turn = if a == b { 3 } else { 1 };
                let want = (dir + turn) % 4;
                if edges[slot[0] as usize].dir == want {
                    slot[0]
                } else {
                    slot[1]
                }
            } as usize;
            if next == start {
                break;
            }
            e = next;
        }
        let ring = corners_of(&path, max_run);
        let lab = label[edges[start].cell] as usize;
        if twice_area(&ring) > 0 {
            debug_assert!(shells[lab].is_none(), "one shell per component");
            shells[lab] = Some(ring);
        } else {
            holes[lab].push(ring);
        }
    }
    shells
        .into_iter()
        .zip(holes)
        .filter_map(|(s, h)| s.map(|shell| CellPolygon { shell, holes: h }))
        .collect()
}

/// The ring of a closed unit path: the corners where it turns (and a point every `max_run`
/// steps along a straight run), starting at a turn, first point repeated at the end.
fn corners_of(path: &[((i64, i64), u8)], max_run: usize) -> LatticeRing {
    let n = path.len();
    // A closed lattice path turns at least four times; start at a turn.
    let first = (0..n)
        .find(|&k| path[k].1 != path[(k + n - 1) % n].1)
        .unwrap_or(0);
    let mut ring = Vec::new();
    let mut run = 0usize;
    for s in 0..n {
        let k = (first + s) % n;
        let prev = path[(k + n - 1) % n].1;
        if s == 0 || path[k].1 != prev || run == max_run {
            ring.push(path[k].0);
            run = 0;
        }
        run += 1;
    }
    ring.push(ring[0]);
    ring
}

/// Twice the signed area of a closed lattice ring (positive counter-clockwise), in cells.
pub fn twice_area(r: &LatticeRing) -> i64 {
    r.windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask(rows_north_first: &[&str]) -> (Vec<bool>, usize, usize) {
        let nrows = rows_north_first.len();
        let ncols = rows_north_first[0].len();
        let mut m = vec![false; ncols * nrows];
        for (r, row) in rows_north_first.iter().enumerate() {
            for (i, c) in row.chars().enumerate() {
                m[(nrows - 1 - r) * ncols + i] = c == '#';
            }
        }
        (m, ncols, nrows)
    }

    #[test]
    fn one_cell_is_a_counter_clockwise_unit_square() {
        let (m, nc, nr) = mask(&["#"]);
        let p = cell_polygons(&m, nc, nr, 100);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].shell, vec![(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)]);
        assert!(p[0].holes.is_empty());
    }

    #[test]
    fn a_ring_of_cells_has_a_clockwise_hole_and_the_area_of_its_cells() {
        let (m, nc, nr) = mask(&["###", "#.#", "###"]);
        let p = cell_polygons(&m, nc, nr, 100);
        assert_eq!(p.len(), 1);
        assert_eq!(twice_area(&p[0].shell), 18);
        assert_eq!(p[0].holes.len(), 1);
        assert_eq!(twice_area(&p[0].holes[0]), -2);
        // Straight runs are one edge: four corners and the closing point.
        assert_eq!(p[0].shell.len(), 5);
    }

    #[test]
    fn cells_touching_at_a_corner_are_two_polygons_sharing_that_corner() {
        let (m, nc, nr) = mask(&[".#", "#."]);
        let p = cell_polygons(&m, nc, nr, 100);
        assert_eq!(p.len(), 2);
        assert!(p[0].shell.contains(&(1, 1)) && p[1].shell.contains(&(1, 1)));
    }

    #[test]
    fn a_pinched_hole_becomes_a_hole_touching_its_shell_not_a_self_touching_ring() {
        // The unburnt cell in the middle row touches the outside only at a corner: one polygon,
        // a shell and a one-cell hole sharing that corner, each ring visiting it once.
        let (m, nc, nr) = mask(&["##.", "#.#", "###"]);
        let p = cell_polygons(&m, nc, nr, 100);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].holes.len(), 1);
        assert_eq!(twice_area(&p[0].holes[0]), -2);
        // Seven cells and the hole's one.
        assert_eq!(twice_area(&p[0].shell), 16);
        for r in std::iter::once(&p[0].shell).chain(&p[0].holes) {
            let mut pts = r[..r.len() - 1].to_vec();
            pts.sort_unstable();
            let n = pts.len();
            pts.dedup();
            assert_eq!(pts.len(), n, "a ring visits a corner twice: {r:?}");
        }
    }

    #[test]
    fn long_edges_are_split_at_the_cap() {
        let (m, nc, nr) = mask(&["#####"]);
        let p = cell_polygons(&m, nc, nr, 2);
        let longest = p[0]
            .shell
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).abs() + (w[1].1 - w[0].1).abs())
            .max();
        assert_eq!(longest, Some(2));
        assert_eq!(twice_area(&p[0].shell), 10);
    }
}
