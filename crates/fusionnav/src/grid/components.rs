//! Connected components of the passable cells: whether any path joins two cells, in O(1) per
//! question after one pass over the grid.

use super::{DiagonalRule, OccupancyGrid};

/// A label per cell: 0 for blocked cells, and the same positive label for passable cells joined
/// by a path of 8-connected steps under a [`DiagonalRule`].
///
/// Under [`DiagonalRule::NoCornerCutting`] and [`DiagonalRule::OneFree`] every allowed diagonal
/// step has a free side cell, so it can be replaced by two straight steps: the components are the
/// 4-connected ones. Under [`DiagonalRule::Any`] they are the 8-connected ones.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, Components, DiagonalRule, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(2, 2, 1.0).unwrap();
/// grid.set(Cell::new(1, 0), CellState::Occupied);
/// grid.set(Cell::new(0, 1), CellState::Occupied);
/// let (a, b) = (grid.index(Cell::new(0, 0)), grid.index(Cell::new(1, 1)));
/// assert!(!Components::new(&grid, DiagonalRule::NoCornerCutting).connected(a, b));
/// assert!(Components::new(&grid, DiagonalRule::Any).connected(a, b));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    labels: Vec<u32>,
    count: u32,
}

impl Components {
    /// Labels the passable cells of `grid` (under its unknown policy) by a flood fill.
    pub fn new(grid: &OccupancyGrid, rule: DiagonalRule) -> Self {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let mut labels = vec![0u32; grid.len()];
        let free: Vec<bool> = grid.blocked_mask().into_iter().map(|b| !b).collect();
        let diagonals = rule == DiagonalRule::Any;
        let mut stack = Vec::new();
        let mut count = 0u32;
        for seed in 0..labels.len() {
            if !free[seed] || labels[seed] != 0 {
                continue;
            }
            count += 1;
            labels[seed] = count;
            stack.push(seed);
            while let Some(i) = stack.pop() {
                let (x, y) = (i % w, i / w);
                let mut visit = |j: usize| {
                    if free[j] && labels[j] == 0 {
                        labels[j] = count;
                        stack.push(j);
                    }
                };
                let (e, wst, n, s) = (x + 1 < w, x > 0, y + 1 < h, y > 0);
                if e {
                    visit(i + 1);
                }
                if wst {
                    visit(i - 1);
                }
                if n {
                    visit(i + w);
                }
                if s {
                    visit(i - w);
                }
                if diagonals {
                    if n && e {
                        visit(i + w + 1);
                    }
                    if n && wst {
                        visit(i + w - 1);
                    }
                    if s && e {
                        visit(i - w + 1);
                    }
                    if s && wst {
                        visit(i - w - 1);
                    }
                }
            }
        }
        Self { labels, count }
    }

    /// Whether a path joins the cells with indices `a` and `b` (false if either is blocked).
    #[inline]
    pub fn connected(&self, a: usize, b: usize) -> bool {
        let la = self.labels[a];
        la != 0 && la == self.labels[b]
    }

    /// Number of components.
    pub fn count(&self) -> u32 {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, CellState};

    #[test]
    fn a_wall_splits_the_grid_and_unknown_follows_the_policy() {
        let mut grid = OccupancyGrid::new(5, 3, 1.0).unwrap();
        for y in 0..3 {
            grid.set(Cell::new(2, y), CellState::Unknown);
        }
        let c = Components::new(&grid, DiagonalRule::NoCornerCutting);
        assert_eq!(c.count(), 2);
        assert!(c.connected(0, 5));
        assert!(!c.connected(0, 4));
        assert!(!c.connected(2, 2));
        let open = grid.with_unknown_policy(crate::grid::UnknownPolicy::Free);
        let c = Components::new(&open, DiagonalRule::NoCornerCutting);
        assert_eq!(c.count(), 1);
        assert!(c.connected(0, 14));
    }
}
