//! A minimal HDF5 writer for the tests' BEMIO files: groups and contiguous datasets of f64,
//! i32 or a fixed-length string, in the file format MATLAB's `h5create`/`H5G.create` write by
//! default (superblock 0, version-1 object headers, symbol-table groups: a version-1 B-tree,
//! a local heap and one symbol-table node per group). No crate writes HDF5 without the C
//! library, and the reader under test (`hdf5-reader`) must read what WEC-Sim writes, not what
//! a Rust writer happens to produce: this one follows the format specification
//! (HDF5 File Format Specification version 3.0, sections II–IV) for that subset.

/// A node of the file's tree.
pub(crate) enum Node {
    /// A group and its members (written sorted by name, as the format needs).
    Group(Vec<(String, Node)>),
    /// A dataset of f64 (C order) with its shape; an empty shape is a scalar.
    F64(Vec<u64>, Vec<f64>),
    /// A scalar i32 dataset (python bemio writes integers where MATLAB writes doubles).
    I32(i32),
    /// A scalar fixed-length string (as MATLAB's `H5T_C_S1` with `set_size`).
    Str(String),
}

impl Node {
    /// A group from (name, node) pairs.
    pub(crate) fn group<const N: usize>(members: [(&str, Node); N]) -> Node {
        Node::Group(
            members
                .into_iter()
                .map(|(n, v)| (n.to_string(), v))
                .collect(),
        )
    }
    /// A scalar f64.
    pub(crate) fn scalar(x: f64) -> Node {
        Node::F64(Vec::new(), vec![x])
    }
    /// A vector of f64.
    pub(crate) fn vector(x: Vec<f64>) -> Node {
        Node::F64(vec![x.len() as u64], x)
    }
}

const UNDEF: u64 = u64::MAX;
/// Group leaf node K: a symbol-table node holds up to 2K entries.
const LEAF_K: u16 = 16;

struct Buf(Vec<u8>);

impl Buf {
    fn align(&mut self) {
        while !self.0.len().is_multiple_of(8) {
            self.0.push(0);
        }
    }
    fn at(&self) -> u64 {
        self.0.len() as u64
    }
    fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    fn u16(&mut self, x: u16) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn bytes(&mut self, b: &[u8]) {
        self.0.extend_from_slice(b);
    }
}

/// One header message: its type and data (padded to 8 bytes when written).
struct Msg(u16, Vec<u8>);

fn object_header(buf: &mut Buf, msgs: &[Msg]) -> u64 {
    buf.align();
    let addr = buf.at();
    let size: usize = msgs.iter().map(|m| 8 + m.1.len().next_multiple_of(8)).sum();
    buf.u8(1);
    buf.u8(0);
    buf.u16(msgs.len() as u16);
    buf.u32(1);
    buf.u32(size as u32);
    buf.u32(0);
    for Msg(kind, data) in msgs {
        buf.u16(*kind);
        buf.u16(data.len().next_multiple_of(8) as u16);
        buf.u8(0);
        buf.bytes(&[0, 0, 0]);
        buf.bytes(data);
        buf.align();
    }
    addr
}

/// Dataspace message, version 1 (rank 0 is a scalar).
fn dataspace(shape: &[u64]) -> Msg {
    let mut d = vec![1, shape.len() as u8, 0, 0, 0, 0, 0, 0];
    for &n in shape {
        d.extend_from_slice(&n.to_le_bytes());
    }
    Msg(0x0001, d)
}

fn f64_type() -> Msg {
    // Class 1 (floating point), version 1; little-endian, implied mantissa msb, sign at bit 63.
    let mut d = vec![0x11, 0x20, 63, 0];
    d.extend_from_slice(&8u32.to_le_bytes());
    d.extend_from_slice(&0u16.to_le_bytes()); // bit offset
    d.extend_from_slice(&64u16.to_le_bytes()); // precision
    d.extend_from_slice(&[52, 11, 0, 52]); // exponent location, size; mantissa location, size
    d.extend_from_slice(&1023u32.to_le_bytes());
    Msg(0x0003, d)
}

fn i32_type() -> Msg {
    // Class 0 (fixed point), version 1; little-endian, signed.
    let mut d = vec![0x10, 0x08, 0, 0];
    d.extend_from_slice(&4u32.to_le_bytes());
    d.extend_from_slice(&0u16.to_le_bytes());
    d.extend_from_slice(&32u16.to_le_bytes());
    Msg(0x0003, d)
}

fn string_type(len: usize) -> Msg {
    // Class 3 (string), version 1; null-terminated, ASCII.
    let mut d = vec![0x13, 0x00, 0, 0];
    d.extend_from_slice(&(len as u32).to_le_bytes());
    Msg(0x0003, d)
}

/// Fill value message, version 2: allocated early, never written, undefined.
fn fill_value() -> Msg {
    Msg(0x0005, vec![2, 1, 0, 0])
}

/// Data layout message, version 3, contiguous.
fn layout(addr: u64, size: u64) -> Msg {
    let mut d = vec![3, 1];
    d.extend_from_slice(&addr.to_le_bytes());
    d.extend_from_slice(&size.to_le_bytes());
    Msg(0x0008, d)
}

fn dataset(buf: &mut Buf, shape: &[u64], kind: Msg, raw: &[u8]) -> u64 {
    buf.align();
    let data = buf.at();
    buf.bytes(raw);
    object_header(
        buf,
        &[
            dataspace(shape),
            kind,
            fill_value(),
            layout(data, raw.len() as u64),
        ],
    )
}

/// Writes `node` and what it holds; the address of its object header, and for a group the
/// addresses of its B-tree and local heap (the cache of a symbol-table entry).
fn write(buf: &mut Buf, node: &Node) -> (u64, Option<(u64, u64)>) {
    match node {
        Node::F64(shape, x) => {
            assert_eq!(shape.iter().product::<u64>().max(1), x.len() as u64);
            let raw: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
            (dataset(buf, shape, f64_type(), &raw), None)
        }
        Node::I32(x) => (dataset(buf, &[], i32_type(), &x.to_le_bytes()), None),
        Node::Str(s) => {
            let mut raw = s.as_bytes().to_vec();
            raw.push(0);
            (dataset(buf, &[], string_type(raw.len()), &raw), None)
        }
        Node::Group(members) => {
            let mut members: Vec<&(String, Node)> = members.iter().collect();
            members.sort_by(|a, b| a.0.as_bytes().cmp(b.0.as_bytes()));
            assert!(
                members.len() <= 2 * LEAF_K as usize,
                "one symbol-table node"
            );
            let children: Vec<(u64, Option<(u64, u64)>)> =
                members.iter().map(|(_, n)| write(buf, n)).collect();
            // Local heap: the empty name at offset 0, then each name, 8-byte aligned.
            let mut heap = vec![0u8; 8];
            let mut offsets = Vec::new();
            for (name, _) in &members {
                offsets.push(heap.len() as u64);
                heap.extend_from_slice(name.as_bytes());
                heap.push(0);
                while !heap.len().is_multiple_of(8) {
                    heap.push(0);
                }
            }
            buf.align();
            let heap_data = buf.at();
            buf.bytes(&heap);
            let heap_addr = buf.at();
            buf.bytes(b"HEAP");
            buf.bytes(&[0, 0, 0, 0]);
            buf.u64(heap.len() as u64);
            buf.u64(UNDEF);
            buf.u64(heap_data);
            // One symbol-table node holding every member.
            let snod = buf.at();
            buf.bytes(b"SNOD");
            buf.u8(1);
            buf.u8(0);
            buf.u16(members.len() as u16);
            for (&(addr, cache), &offset) in children.iter().zip(&offsets) {
                buf.u64(offset);
                buf.u64(addr);
                let (btree, hp) = cache.unwrap_or((0, 0));
                buf.u32(u32::from(cache.is_some()));
                buf.u32(0);
                buf.u64(btree);
                buf.u64(hp);
            }
            // The unused entries of a full node (2K), as the library allocates it.
            buf.bytes(&vec![0u8; 40 * (2 * LEAF_K as usize - children.len())]);
            // A one-leaf version-1 B-tree of group nodes: key 0 (""), the node, the last name.
            let btree = buf.at();
            buf.bytes(b"TREE");
            buf.u8(0);
            buf.u8(0);
            buf.u16(1);
            buf.u64(UNDEF);
            buf.u64(UNDEF);
            buf.u64(0);
            buf.u64(snod);
            buf.u64(offsets.last().copied().unwrap_or(0));
            // The rest of a full node (2K group-internal entries) as the library allocates it.
            buf.bytes(&vec![0u8; 16 * 2 * 16]);
            let mut msg = Vec::new();
            msg.extend_from_slice(&btree.to_le_bytes());
            msg.extend_from_slice(&heap_addr.to_le_bytes());
            (
                object_header(buf, &[Msg(0x0011, msg)]),
                Some((btree, heap_addr)),
            )
        }
    }
}

/// The bytes of an HDF5 file whose root group is `root`.
pub(crate) fn file(root: &Node) -> Vec<u8> {
    let mut buf = Buf(vec![0u8; 96]);
    let (root_addr, cache) = write(&mut buf, root);
    let (btree, heap) = cache.expect("the root is a group");
    let end = buf.at();
    let mut sb = Buf(Vec::new());
    sb.bytes(b"\x89HDF\r\n\x1a\n");
    sb.bytes(&[0, 0, 0, 0, 0, 8, 8, 0]);
    sb.u16(LEAF_K);
    sb.u16(16);
    sb.u32(0);
    sb.u64(0);
    sb.u64(UNDEF);
    sb.u64(end);
    sb.u64(UNDEF);
    sb.u64(0);
    sb.u64(root_addr);
    sb.u32(1);
    sb.u32(0);
    sb.u64(btree);
    sb.u64(heap);
    assert_eq!(sb.0.len(), 96);
    buf.0[..96].copy_from_slice(&sb.0);
    buf.0
}
