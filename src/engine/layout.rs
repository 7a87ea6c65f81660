//! The layout of the unknowns: which global dofs belong to which node or point mass.
//!
//! Every owner of dofs (a beam node, a point mass, later a solid node) holds one contiguous block of global
//! dofs whose count and meaning come from its [`NodeKind`]: a beam node has (x, y, θ), a point mass (x, y), a
//! solid node (x, y, z). Blocks are numbered in the order their owners are added, so a model whose beams are
//! added first has beam node `i` at `3i, 3i + 1, 3i + 2` and its point masses after them. The Lagrange
//! multipliers follow all dofs (see [`System`](super::System)); they are not part of this layout.

use std::ops::Range;

/// The meaning of one dof inside its owner's block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dof {
    /// Translation (absolute position) along x.
    X,
    /// Translation (absolute position) along y.
    Y,
    /// Translation (absolute position) along z.
    Z,
    /// Rotation about z, measured from the reference configuration.
    Theta,
}

/// What kind of owner a dof block belongs to, and so which dofs it holds, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// Node of a 2D beam: (x, y, θ).
    Beam2d,
    /// Point mass in the plane: (x, y).
    Point2d,
    /// Node of a 3D solid element: (x, y, z).
    Solid3d,
    /// The internal unknowns of an element group (the continuum pole's mesh displacements): a block of any
    /// length whose dofs have no name here; the group gives them their meaning.
    Internal,
}

impl NodeKind {
    /// The dofs of this kind, in their order inside the block.
    pub const fn dofs(self) -> &'static [Dof] {
        match self {
            NodeKind::Beam2d => &[Dof::X, Dof::Y, Dof::Theta],
            NodeKind::Point2d => &[Dof::X, Dof::Y],
            NodeKind::Solid3d => &[Dof::X, Dof::Y, Dof::Z],
            NodeKind::Internal => &[],
        }
    }

    /// Number of named dofs of this kind (0 for [`NodeKind::Internal`], whose block length is its own).
    pub const fn n_dof(self) -> usize {
        self.dofs().len()
    }

    /// Position of `dof` inside the block, if this kind has it.
    pub fn local(self, dof: Dof) -> Option<usize> {
        self.dofs().iter().position(|&d| d == dof)
    }
}

/// Blocks of global dofs, one per owner, in the order the owners were added.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DofLayout {
    first: Vec<usize>,
    len: Vec<usize>,
    kind: Vec<NodeKind>,
    n_dof: usize,
}

impl DofLayout {
    /// Appends a block for a new owner of `kind`; returns the block's index.
    pub fn push(&mut self, kind: NodeKind) -> usize {
        self.push_len(kind, kind.n_dof())
    }

    /// Appends a block of `n` internal unknowns of an element group; returns the block's index.
    pub fn push_internal(&mut self, n: usize) -> usize {
        self.push_len(NodeKind::Internal, n)
    }

    fn push_len(&mut self, kind: NodeKind, n: usize) -> usize {
        self.first.push(self.n_dof);
        self.len.push(n);
        self.kind.push(kind);
        self.n_dof += n;
        self.first.len() - 1
    }

    /// Number of blocks.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// True when there is no block.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// Total number of dofs.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    /// Kind of block `b`.
    pub fn kind(&self, b: usize) -> NodeKind {
        self.kind[b]
    }

    /// Global dofs of block `b`.
    pub fn range(&self, b: usize) -> Range<usize> {
        let f = self.first[b];
        f..f + self.len[b]
    }

    /// Global index of `dof` in block `b`; panics if the block's kind has no such dof.
    pub fn dof(&self, b: usize, dof: Dof) -> usize {
        let k = self.kind[b];
        match k.local(dof) {
            Some(l) => self.first[b] + l,
            None => panic!("a {k:?} block has no {dof:?} dof"),
        }
    }

    /// Block that owns global dof `d` (blocks are contiguous and increasing, so a binary search).
    pub fn block_of(&self, d: usize) -> usize {
        self.first.partition_point(|&f| f <= d) - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_contiguous_in_add_order() {
        let mut l = DofLayout::default();
        let a = l.push(NodeKind::Beam2d);
        let b = l.push(NodeKind::Beam2d);
        let m = l.push(NodeKind::Point2d);
        let s = l.push(NodeKind::Solid3d);
        let g = l.push_internal(4);
        assert_eq!(l.range(g), 11..15);
        assert_eq!(l.block_of(14), g);
        assert_eq!(l.range(a), 0..3);
        assert_eq!(l.range(b), 3..6);
        assert_eq!(l.range(m), 6..8);
        assert_eq!(l.range(s), 8..11);
        assert_eq!(l.dof(b, Dof::Theta), 5);
        assert_eq!(l.dof(s, Dof::Z), 10);
        assert_eq!(l.n_dof(), 15);
        assert_eq!(
            (0..11).map(|d| l.block_of(d)).collect::<Vec<_>>(),
            [0, 0, 0, 1, 1, 1, 2, 2, 3, 3, 3]
        );
    }
}
