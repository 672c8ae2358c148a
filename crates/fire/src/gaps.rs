//! The non-fuel geometry of a fuel bed that breaching reads ([`crate::breach`]): which cells
//! border non-fuel, and how far beyond the active cells the sweep must look.

use crate::fuel::FuelBed;

/// Farthest a breach is searched, cells (100 m on 20-m cells): a gap this wide is beyond any
/// flame's reach here (a 100 MW/m crown fire's flame is 57 m long) and is the spotting
/// stage's to cross.
pub const SEARCH_CELLS: usize = 5;

/// Per padded cell: true for a burnable cell with a non-fuel neighbour (ghosts, beyond the
/// domain's edge, count as non-fuel), the only cells a breach can leave or reach.
pub fn near_non_fuel(fuel: &FuelBed) -> Vec<bool> {
    let d = fuel.dims;
    let offsets = d.neighbour_offsets();
    let mut flag = vec![false; d.len()];
    for j in 0..d.ny {
        for i in 0..d.nx {
            let k = d.idx(i, j);
            flag[k] = fuel.burnable(k)
                && offsets
                    .iter()
                    .any(|&o| !fuel.burnable((k as isize + o) as usize));
        }
    }
    flag
}

/// How many cells beyond the active cells' neighbours the sweep must cover for a breach to
/// land: [`SEARCH_CELLS`] - 1 where the domain holds non-fuel cells, else 0 (the domain's edge
/// alone breaks nothing a breach could cross).
pub fn sweep_margin(fuel: &FuelBed) -> usize {
    let d = fuel.dims;
    let any = (0..d.ny).any(|j| (0..d.nx).any(|i| !fuel.burnable(d.idx(i, j))));
    if any {
        SEARCH_CELLS - 1
    } else {
        0
    }
}
