//! VTK output: one unstructured grid (`.vtu`, VTK's XML format) per frame, and the `.pvd`
//! collection index that ParaView reads as a time series.
//!
//! The XML is written here rather than through vtkio: its writer pushes every value through
//! the compressor one at a time (0.6 s for a 72 000-particle frame with zlib) and gives an
//! array whose byte size is a multiple of the block size an empty extra block that VTK's own
//! reader refuses. vtkio reads the files back in the tests. The layout is VTK's (the "VTK
//! File Formats" document): binary data inline as base64, a UInt64 header; compressed arrays
//! are cut into blocks of about 32 KiB, each compressed alone, the header `[blocks, block
//! size, size of the last partial block (0 if none), compressed size of each block]`
//! base64-encoded apart from the blocks. Readers disagree on an array with no partial block
//! (VTK reads it, vtkio does not), so the block size is chosen to leave one: 32 KiB, or the
//! next multiple of 8 bytes above that does not divide the array. A frame without particles is
//! written uncompressed (vtkio cannot read a compressed array of no blocks).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;

use crate::{Frame, FrameBody, FrameError, VtkCompression, von_mises};

/// The block size of compressed arrays: VTK's own default.
const BLOCK: usize = 32 * 1024;

/// zlib's level: 1, the fastest. On a 72 000-particle frame it writes 4.31 MB in 48 ms where
/// level 6 writes 4.19 MB in 334 ms (docs/frames.md).
const ZLIB_LEVEL: u32 = 1;

/// Values a data array can hold, with their VTK type name.
trait Value: Copy {
    const TYPE: &'static str;
    fn put(self, out: &mut Vec<u8>);
}

impl Value for f64 {
    const TYPE: &'static str = "Float64";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Value for u64 {
    const TYPE: &'static str = "UInt64";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Value for u32 {
    const TYPE: &'static str = "UInt32";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Value for u8 {
    const TYPE: &'static str = "UInt8";
    fn put(self, out: &mut Vec<u8>) {
        out.push(self);
    }
}

/// The base64 text of one array's bytes, with its header.
fn encode(bytes: &[u8], compression: VtkCompression) -> std::io::Result<String> {
    let mut text = String::with_capacity(bytes.len() * 4 / 3 + 64);
    let u64s = |values: &[usize]| -> Vec<u8> {
        values
            .iter()
            .flat_map(|&v| (v as u64).to_le_bytes())
            .collect()
    };
    if compression == VtkCompression::None {
        let mut raw = u64s(&[bytes.len()]);
        raw.extend_from_slice(bytes);
        BASE64.encode_string(&raw, &mut text);
        return Ok(text);
    }
    // A block size that leaves a partial last block (see the module doc).
    let mut size = BLOCK;
    while bytes.len().is_multiple_of(size) {
        size += 8;
    }
    let mut blocks = Vec::with_capacity(bytes.len().div_ceil(size));
    for block in bytes.chunks(size) {
        blocks.push(match compression {
            VtkCompression::Lz4 => lz4_flex::block::compress(block),
            _ => {
                let level = flate2::Compression::new(ZLIB_LEVEL);
                let mut z = flate2::write::ZlibEncoder::new(Vec::with_capacity(block.len()), level);
                z.write_all(block)?;
                z.finish()?
            }
        });
    }
    let mut header = vec![blocks.len(), size, bytes.len() % size];
    header.extend(blocks.iter().map(Vec::len));
    BASE64.encode_string(u64s(&header), &mut text);
    BASE64.encode_string(blocks.concat(), &mut text);
    Ok(text)
}

/// The XML of a VTU file being assembled.
struct Vtu {
    xml: String,
    compression: VtkCompression,
}

impl Vtu {
    /// One `DataArray` element of `components` values per point (or cell).
    fn array<T: Value>(
        &mut self,
        name: &str,
        components: usize,
        values: impl IntoIterator<Item = T>,
    ) -> std::io::Result<()> {
        let mut bytes = Vec::new();
        for v in values {
            v.put(&mut bytes);
        }
        let _ = write!(self.xml, "<DataArray type=\"{}\" Name=\"{name}\"", T::TYPE);
        if components != 1 {
            let _ = write!(self.xml, " NumberOfComponents=\"{components}\"");
        }
        self.xml.push_str(" format=\"binary\">\n");
        self.xml.push_str(&encode(&bytes, self.compression)?);
        self.xml.push_str("\n</DataArray>\n");
        Ok(())
    }
}

/// Every body's values of one field, in particle order, or `None` unless every body has it (a
/// point-data array must cover every point).
fn gather<'a, T: 'a>(
    frame: &'a Frame,
    field: impl Fn(&'a FrameBody) -> Option<&'a Vec<T>>,
) -> Option<Vec<&'a T>> {
    if frame.bodies.is_empty() || !frame.bodies.iter().all(|b| field(b).is_some()) {
        return None;
    }
    Some(
        frame
            .bodies
            .iter()
            .flat_map(|b| field(b).into_iter().flatten())
            .collect(),
    )
}

/// The frame as a VTU file's bytes: every particle a vertex cell, with point data `body` (the
/// body's index, UInt32), `color` (RGB, UInt8 × 3), when every body gives particle classes
/// `peripheral` (UInt8, 1 on the surface), and each field that every body carries, Float64:
/// `velocity` and `displacement` (vectors), `strain` and `damage` (scalars), `stress` (a 3 × 3
/// tensor, row-major) with `von_mises` beside it. Points are Float64, so positions are exact.
/// Arrays are compressed with `compression`.
pub(crate) fn vtu_bytes(
    frame: &Frame,
    compression: VtkCompression,
    path_for_errors: &Path,
) -> Result<Vec<u8>, FrameError> {
    write_vtu(frame, compression).map_err(|e| FrameError::Vtk {
        path: path_for_errors.to_path_buf(),
        message: e.to_string(),
    })
}

fn write_vtu(frame: &Frame, compression: VtkCompression) -> std::io::Result<Vec<u8>> {
    let n = frame.particle_count();
    let compression = if n == 0 {
        VtkCompression::None
    } else {
        compression
    };
    let mut vtu = Vtu {
        xml: String::with_capacity(64 * n + 4096),
        compression,
    };
    let compressor = match compression {
        VtkCompression::None => "",
        VtkCompression::Zlib => " compressor=\"vtkZLibDataCompressor\"",
        VtkCompression::Lz4 => " compressor=\"vtkLZ4DataCompressor\"",
    };
    let _ = writeln!(
        vtu.xml,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt64\"{compressor}>\n<UnstructuredGrid>\n\
         <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    let velocity = gather(frame, |b| b.fields.velocity.as_ref());
    let displacement = gather(frame, |b| b.fields.displacement.as_ref());
    let strain = gather(frame, |b| b.fields.strain.as_ref());
    let damage = gather(frame, |b| b.fields.damage.as_ref());
    let stress = gather(frame, |b| b.fields.stress.as_ref());
    let classes = gather(frame, |b| b.peripheral.as_ref());
    // The active attributes ParaView colours by and draws glyphs with at first.
    let mut active = String::from(" Scalars=\"body\"");
    if velocity.is_some() {
        active.push_str(" Vectors=\"velocity\"");
    }
    if stress.is_some() {
        active.push_str(" Tensors=\"stress\"");
    }
    let _ = writeln!(vtu.xml, "<PointData{active}>");
    // Body counts beyond u32 cannot occur in a scene that fits in memory.
    let body_of = frame.bodies.iter().enumerate().flat_map(|(b, body)| {
        std::iter::repeat_n(u32::try_from(b).unwrap_or(u32::MAX), body.positions.len())
    });
    vtu.array("body", 1, body_of)?;
    let colors = frame
        .bodies
        .iter()
        .flat_map(|b| std::iter::repeat_n(b.color, b.positions.len()).flatten());
    vtu.array("color", 3, colors)?;
    if let Some(c) = classes {
        vtu.array("peripheral", 1, c.into_iter().map(|&p| u8::from(p)))?;
    }
    let xyz = |v: &acme_shape::Vector| [v.x, v.y, v.z];
    if let Some(v) = velocity {
        vtu.array("velocity", 3, v.into_iter().flat_map(xyz))?;
    }
    if let Some(v) = displacement {
        vtu.array("displacement", 3, v.into_iter().flat_map(xyz))?;
    }
    if let Some(v) = strain {
        vtu.array("strain", 1, v.into_iter().copied())?;
    }
    if let Some(v) = damage {
        vtu.array("damage", 1, v.into_iter().copied())?;
    }
    if let Some(v) = stress {
        let tensor = |s: &crate::Stress| {
            let [xx, yy, zz, yz, xz, xy] = *s;
            [xx, xy, xz, xy, yy, yz, xz, yz, zz]
        };
        vtu.array("stress", 9, v.iter().flat_map(|s| tensor(s)))?;
        vtu.array("von_mises", 1, v.into_iter().map(von_mises))?;
    }
    vtu.xml.push_str("</PointData>\n<Points>\n");
    let points = frame
        .bodies
        .iter()
        .flat_map(|b| b.positions.iter().flat_map(xyz));
    vtu.array("Points", 3, points)?;
    vtu.xml.push_str("</Points>\n<Cells>\n");
    let n64 = n as u64;
    vtu.array("connectivity", 1, 0..n64)?;
    vtu.array("offsets", 1, 1..=n64)?;
    // VTK_VERTEX.
    vtu.array("types", 1, std::iter::repeat_n(1u8, n))?;
    vtu.xml
        .push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    Ok(vtu.xml.into_bytes())
}

/// The `.pvd` index: one `DataSet` per frame with its simulated time. File names are our own
/// (`frame_000042.vtu`), so they need no XML escaping.
pub(crate) fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut s = String::with_capacity(128 + 80 * entries.len());
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    s.push_str("  <Collection>\n");
    for (time, file) in entries {
        // `{:e}` is the shortest form that reads back to the same double.
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{time:e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    s.push_str("  </Collection>\n");
    s.push_str("</VTKFile>\n");
    s
}
