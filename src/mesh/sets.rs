//! Typed node sets of a block mesh and the size of its structured grid,
//! shared by [`QuadMesh`](super::QuadMesh) and [`HexMesh`](super::HexMesh).
//!
//! The sets the solver uses have fields: `top` (glued to the mount),
//! `bottom` (the contact surface), `leading` and `trailing` (the two side
//! faces: the counter surface moves from `leading` towards `trailing`),
//! `free` (the contact candidates: every boundary node not in `top`) and,
//! in 3D, `front` (y = 0) and `back` (y = width). Any other set read from a
//! file is kept by name in `other`. An empty set is an absent set.
//!
//! Files name the sets in upper case (`TOP`, `BOTTOM`, ...); the lower-case
//! names are the accessors' keys ([`NodeSets::get`]).

use std::collections::BTreeMap;

/// Node counts of a structured grid: `nx` elements along the block
/// (leading -> trailing for the mesher's layout), `ny` through the height.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Grid {
    pub nx: usize,
    pub ny: usize,
}

/// The node sets of a mesh (sorted, 0-based node ids); see the module doc.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NodeSets {
    /// Glued to the mount (fixed in the FE model).
    pub top: Vec<usize>,
    /// The contact surface.
    pub bottom: Vec<usize>,
    /// The side face the counter surface reaches first.
    pub leading: Vec<usize>,
    /// The side face the counter surface leaves last.
    pub trailing: Vec<usize>,
    /// Contact candidates: every boundary node not in `top`.
    pub free: Vec<usize>,
    /// 3D: the face at y = 0.
    pub front: Vec<usize>,
    /// 3D: the face at y = width.
    pub back: Vec<usize>,
    /// Any other named set (lower-case names).
    pub other: BTreeMap<String, Vec<usize>>,
}

/// Names of the typed sets, in the order of [`NodeSets::iter`] before sorting.
const TYPED: [&str; 7] = [
    "top", "bottom", "leading", "trailing", "free", "front", "back",
];

impl NodeSets {
    fn typed(&self, name: &str) -> Option<&Vec<usize>> {
        Some(match name {
            "top" => &self.top,
            "bottom" => &self.bottom,
            "leading" => &self.leading,
            "trailing" => &self.trailing,
            "free" => &self.free,
            "front" => &self.front,
            "back" => &self.back,
            _ => return None,
        })
    }

    fn typed_mut(&mut self, name: &str) -> Option<&mut Vec<usize>> {
        Some(match name {
            "top" => &mut self.top,
            "bottom" => &mut self.bottom,
            "leading" => &mut self.leading,
            "trailing" => &mut self.trailing,
            "free" => &mut self.free,
            "front" => &mut self.front,
            "back" => &mut self.back,
            _ => return None,
        })
    }

    /// A set by lower-case name, `None` when absent (or empty).
    pub fn get(&self, name: &str) -> Option<&[usize]> {
        self.typed(name)
            .or_else(|| self.other.get(name))
            .filter(|v| !v.is_empty())
            .map(|v| v.as_slice())
    }

    /// Whether the set `name` is present (non-empty).
    pub fn contains_key(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// Put `ids` (sorted and deduplicated here) under `name`; returns the
    /// set it replaces, if any.
    pub fn insert(&mut self, name: String, mut ids: Vec<usize>) -> Option<Vec<usize>> {
        ids.sort_unstable();
        ids.dedup();
        let old = match self.typed_mut(&name) {
            Some(slot) => std::mem::replace(slot, ids),
            None => self.other.insert(name, ids).unwrap_or_default(),
        };
        (!old.is_empty()).then_some(old)
    }

    /// Take the set `name` out (it becomes absent).
    pub fn remove(&mut self, name: &str) -> Option<Vec<usize>> {
        let old = match self.typed_mut(name) {
            Some(slot) => std::mem::take(slot),
            None => self.other.remove(name).unwrap_or_default(),
        };
        (!old.is_empty()).then_some(old)
    }

    /// The present sets by name, in name order (the order of the files).
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[usize])> {
        let mut v: Vec<(&str, &[usize])> = TYPED
            .iter()
            .filter_map(|&n| self.get(n).map(|s| (n, s)))
            .chain(
                self.other
                    .iter()
                    .filter(|(_, s)| !s.is_empty())
                    .map(|(n, s)| (n.as_str(), s.as_slice())),
            )
            .collect();
        v.sort_by(|a, b| a.0.cmp(b.0));
        v.into_iter()
    }

    /// Sizes of the present sets by name.
    pub fn sizes(&self) -> BTreeMap<String, usize> {
        self.iter().map(|(n, s)| (n.to_string(), s.len())).collect()
    }

    /// Exchange `leading` and `trailing` (turns the sliding direction around).
    pub fn swap_leading_trailing(&mut self) {
        std::mem::swap(&mut self.leading, &mut self.trailing);
    }

    /// Every set mapped through `f` (for example, node ids of an extrusion).
    pub fn map(&self, f: impl Fn(&[usize]) -> Vec<usize>) -> NodeSets {
        let g = |v: &Vec<usize>| if v.is_empty() { Vec::new() } else { f(v) };
        NodeSets {
            top: g(&self.top),
            bottom: g(&self.bottom),
            leading: g(&self.leading),
            trailing: g(&self.trailing),
            free: g(&self.free),
            front: g(&self.front),
            back: g(&self.back),
            other: self.other.iter().map(|(k, v)| (k.clone(), g(v))).collect(),
        }
    }

    /// The sets of a structured `nx` x `ny` grid with node `(i, j)` at id
    /// `j (nx + 1) + i` (see [`super::structured`]): `leading` at `i = 0`.
    pub fn structured(grid: Grid) -> NodeSets {
        let Grid { nx, ny } = grid;
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut free: Vec<usize> = (0..=nx).map(|i| id(i, 0)).collect();
        for j in 1..ny {
            free.push(id(0, j));
            free.push(id(nx, j));
        }
        free.sort_unstable();
        NodeSets {
            top: (0..=nx).map(|i| id(i, ny)).collect(),
            bottom: (0..=nx).map(|i| id(i, 0)).collect(),
            leading: (0..=ny).map(|j| id(0, j)).collect(),
            trailing: (0..=ny).map(|j| id(nx, j)).collect(),
            free,
            ..NodeSets::default()
        }
    }
}

impl std::ops::Index<&str> for NodeSets {
    type Output = Vec<usize>;
    /// The set `name`; panics when it is absent (use [`NodeSets::get`]).
    fn index(&self, name: &str) -> &Vec<usize> {
        self.typed(name)
            .or_else(|| self.other.get(name))
            .filter(|v| !v.is_empty())
            .unwrap_or_else(|| panic!("node set '{name}' is absent"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_and_named_sets_by_name() {
        let mut s = NodeSets::structured(Grid { nx: 2, ny: 1 });
        assert_eq!(s.get("bottom"), Some(&[0, 1, 2][..]));
        assert_eq!(&s["top"], &[3, 4, 5]);
        assert_eq!(s.get("front"), None);
        assert_eq!(s.insert("Both".to_lowercase(), vec![3, 0, 3]), None);
        assert_eq!(s.get("both"), Some(&[0, 3][..]));
        let names: Vec<&str> = s.iter().map(|(n, _)| n).collect();
        assert_eq!(
            names,
            ["both", "bottom", "free", "leading", "top", "trailing"]
        );
        assert_eq!(s.remove("leading"), Some(vec![0, 3]));
        assert!(!s.contains_key("leading"));
        s.swap_leading_trailing();
        assert_eq!(
            (s.get("leading"), s.get("trailing")),
            (Some(&[2, 5][..]), None)
        );
    }
}
