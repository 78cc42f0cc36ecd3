//! `Tree`: a document's values in one flat array, 16 bytes a value.
//!
//! Every value (of a setting or of an element) is one node: where it starts, a 32-bit word
//! packing its kind, its length and how far before it its setting's name starts (names are
//! read back from the source text, which `Sources` keeps for diagnostics anyway), and 8 bytes
//! of payload: the number itself, a string's place in one shared buffer, or where the children
//! of a group, array or list lie. A length or name distance too large for its bits (a long
//! string, a large group, a comment between a name and its value) is kept aside, by node. The
//! children of an aggregate are consecutive nodes, placed when it closes. Only `value`'s views
//! read the nodes; only the grammar writes them.

use super::span::Span;

/// The kinds of values, as stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Kind {
    Group,
    Array,
    List,
    Int,
    Int64,
    Float,
    Bool,
    String,
    BareWord,
}

impl Kind {
    /// The libconfig name of this kind (see `ValueKind::type_name`).
    pub fn type_name(self) -> &'static str {
        match self {
            Kind::Group => "group",
            Kind::Array => "array",
            Kind::List => "list",
            Kind::Int => "int",
            Kind::Int64 => "int64",
            Kind::Float => "float",
            Kind::Bool => "bool",
            Kind::String => "string",
            Kind::BareWord => "bare word",
        }
    }

    /// Whether an array may hold this kind.
    pub fn is_scalar(self) -> bool {
        !matches!(self, Kind::Group | Kind::Array | Kind::List)
    }
}

/// The name start of a node that is an element, not a setting.
pub(crate) const NO_NAME: u32 = u32::MAX;

/// One value as the parser holds it until its siblings are complete and it is placed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    pub kind: Kind,
    pub span: Span,
    /// Where the setting's name starts (`NO_NAME` for an element).
    pub name: u32,
    pub payload: u64,
}

impl Node {
    /// A node for a value of `kind` at `span`, not yet named.
    pub fn new(kind: Kind, span: Span, payload: u64) -> Self {
        Node {
            kind,
            span,
            name: NO_NAME,
            payload,
        }
    }
}

/// The payload of an aggregate: its children are the `len` nodes from `first`.
pub(crate) fn block(first: u32, len: u32) -> u64 {
    (u64::from(first) << 32) | u64::from(len)
}

/// The `(first, len)` of an aggregate's payload (also a string's `(offset, len)`).
pub(crate) fn unblock(payload: u64) -> (u32, u32) {
    ((payload >> 32) as u32, payload as u32)
}

/// The bits of a node's packed word: kind (4), name distance (12), length (16).
const KIND_SHIFT: u32 = 28;
const GAP_SHIFT: u32 = 16;
const GAP_MASK: u32 = 0xFFF;
const LEN_MASK: u32 = 0xFFFF;

/// A value as placed in the tree.
#[derive(Debug, Clone, Copy)]
struct Packed {
    start: u32,
    /// `kind << 28 | gap << 16 | len`: `gap` is how many bytes before `start` the setting's
    /// name starts (0 for an element, which has no name; `GAP_MASK` when kept aside) and `len`
    /// the span's length (`LEN_MASK` when kept aside).
    word: u32,
    payload: u64,
}

/// Every value of a document.
#[derive(Debug, Clone, Default)]
pub(crate) struct Tree {
    nodes: Vec<Packed>,
    /// Name distances and lengths too large for their bits, by node, ascending.
    long_gaps: Vec<(u32, u32)>,
    long_lens: Vec<(u32, u32)>,
    /// The text of every string and bare word value, one after another.
    strings: String,
    /// The top-level settings.
    root: (u32, u32),
}

const KINDS: [Kind; 9] = [
    Kind::Group,
    Kind::Array,
    Kind::List,
    Kind::Int,
    Kind::Int64,
    Kind::Float,
    Kind::Bool,
    Kind::String,
    Kind::BareWord,
];

/// The value kept aside for `node` in `table`.
fn aside(table: &[(u32, u32)], node: u32) -> u32 {
    let i = table.partition_point(|&(n, _)| n < node);
    debug_assert_eq!(table.get(i).map(|e| e.0), Some(node), "nothing kept aside");
    table.get(i).map_or(0, |e| e.1)
}

impl Tree {
    /// Makes room for `more` nodes. Reserving (by the rate of nodes to text seen so far, `done`
    /// bytes of `total`) rather than doubling keeps the spare capacity small in a large file.
    pub fn reserve(&mut self, more: usize, done: usize, total: usize) {
        let needed = self.nodes.len() + more;
        if needed <= self.nodes.capacity() {
            return;
        }
        let predicted = (needed as f64 * total as f64 / done.max(1) as f64 * 1.02) as usize;
        let floor = needed + needed / 8 + 1024;
        self.nodes
            .reserve_exact(predicted.max(floor) - self.nodes.len());
    }

    /// Places `nodes` as consecutive nodes and returns the payload of the aggregate that holds
    /// them.
    pub fn push_block(&mut self, nodes: &[Node]) -> u64 {
        let first = self.nodes.len() as u32;
        for (i, node) in nodes.iter().enumerate() {
            let index = first + i as u32;
            let gap = if node.name == NO_NAME {
                0
            } else {
                let gap = node.span.start - node.name;
                if gap >= GAP_MASK {
                    self.long_gaps.push((index, gap));
                    GAP_MASK
                } else {
                    gap
                }
            };
            let len = node.span.end - node.span.start;
            let len = if len >= LEN_MASK {
                self.long_lens.push((index, len));
                LEN_MASK
            } else {
                len
            };
            self.nodes.push(Packed {
                start: node.span.start,
                word: (node.kind as u32) << KIND_SHIFT | gap << GAP_SHIFT | len,
                payload: node.payload,
            });
        }
        block(first, nodes.len() as u32)
    }

    /// Keeps `text` and returns the payload of a string value holding it.
    pub fn push_string(&mut self, text: &str) -> u64 {
        let offset = self.strings.len() as u32;
        self.strings.push_str(text);
        block(offset, text.len() as u32)
    }

    /// Records the top-level settings (the payload `push_block` returned for them) and drops
    /// the spare capacity.
    pub fn finish(&mut self, root: u64) {
        self.root = unblock(root);
        self.nodes.shrink_to_fit();
        self.long_gaps.shrink_to_fit();
        self.long_lens.shrink_to_fit();
        self.strings.shrink_to_fit();
    }

    /// The `(first, len)` of the top-level settings.
    pub fn root(&self) -> (u32, u32) {
        self.root
    }

    pub fn kind(&self, node: u32) -> Kind {
        KINDS[(self.nodes[node as usize].word >> KIND_SHIFT) as usize]
    }

    pub fn span(&self, node: u32) -> Span {
        let packed = self.nodes[node as usize];
        let len = match packed.word & LEN_MASK {
            LEN_MASK => aside(&self.long_lens, node),
            len => len,
        };
        Span::new(packed.start, packed.start + len)
    }

    /// Where the name of the setting `node` starts.
    pub fn name_start(&self, node: u32) -> u32 {
        let packed = self.nodes[node as usize];
        let gap = match (packed.word >> GAP_SHIFT) & GAP_MASK {
            GAP_MASK => aside(&self.long_gaps, node),
            gap => gap,
        };
        packed.start - gap
    }

    pub fn payload(&self, node: u32) -> u64 {
        self.nodes[node as usize].payload
    }

    /// The text of a string value's payload.
    pub fn string(&self, payload: u64) -> &str {
        let (offset, len) = unblock(payload);
        &self.strings[offset as usize..(offset + len) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_and_name_distances_beyond_their_bits_are_kept_aside() {
        let mut tree = Tree::default();
        let mut named = Node::new(Kind::Float, Span::new(100_000, 100_003), 7);
        named.name = 5;
        let nodes = [
            Node::new(Kind::Int, Span::new(10, 11), 1),
            named,
            Node::new(Kind::List, Span::new(3, 70_003), block(0, 0)),
            Node::new(Kind::BareWord, Span::new(5, 5 + 0xFFFE), 0),
        ];
        let root = tree.push_block(&nodes);
        tree.finish(root);
        assert_eq!(tree.root(), (0, 4));
        let spans: Vec<Span> = (0..4).map(|n| tree.span(n)).collect();
        assert_eq!(spans, nodes.map(|n| n.span));
        let kinds: Vec<Kind> = (0..4).map(|n| tree.kind(n)).collect();
        assert_eq!(kinds, [Kind::Int, Kind::Float, Kind::List, Kind::BareWord]);
        assert_eq!(tree.name_start(1), 5);
        assert_eq!(tree.payload(1), 7);
        assert_eq!((tree.long_gaps.len(), tree.long_lens.len()), (1, 1));
    }
}
