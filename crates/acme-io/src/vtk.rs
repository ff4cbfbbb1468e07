//! VTK output through vtkio: one unstructured grid (`.vtu`) per frame, and the `.pvd` collection
//! index that ParaView reads as a time series. vtkio has no writer for collection files (it
//! knows the data set types only), so the index, a few lines of fixed XML, is written here.

use std::fmt::Write as _;
use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

use crate::{Frame, FrameBody, FrameError, VtkCompression, von_mises};

/// The compression level given to zlib: 6 is zlib's own default (measured in docs/frames.md:
/// higher levels gain a few per cent at twice the time).
const ZLIB_LEVEL: u32 = 6;

/// Every body's values of one field, flattened in particle order, or `None` unless every body
/// has it (a point-data array must cover every point).
fn gather<T: Copy, const N: usize>(
    frame: &Frame,
    field: impl Fn(&FrameBody) -> Option<&Vec<T>>,
    flat: impl Fn(&T) -> [f64; N],
) -> Option<Vec<f64>> {
    if frame.bodies.is_empty() || !frame.bodies.iter().all(|b| field(b).is_some()) {
        return None;
    }
    let mut out = Vec::with_capacity(N * frame.particle_count());
    for body in &frame.bodies {
        for v in field(body).into_iter().flatten() {
            out.extend_from_slice(&flat(v));
        }
    }
    Some(out)
}

/// The frame as a VTU file's bytes: every particle a vertex cell, with point data `body` (the
/// body's index, UInt32), `color` (RGB, UInt8 × 3), when every body gives particle classes
/// `peripheral` (UInt8, 1 on the surface), and each field that every body carries, Float64:
/// `velocity` and `displacement` (vectors), `strain` and `damage` (scalars), `stress` (a 3 × 3
/// tensor, row-major) with `von_mises` beside it. Points are Float64, so positions are exact.
/// Data arrays are compressed with `compression` (base64 of zlib or LZ4 blocks, the VTK XML
/// format's own compression that ParaView reads).
pub(crate) fn vtu_bytes(
    frame: &Frame,
    compression: VtkCompression,
    path_for_errors: &Path,
) -> Result<Vec<u8>, FrameError> {
    let n = frame.particle_count();
    let mut points = Vec::with_capacity(3 * n);
    let mut body_ids = Vec::with_capacity(n);
    let mut colors = Vec::with_capacity(3 * n);
    let with_classes =
        !frame.bodies.is_empty() && frame.bodies.iter().all(|b| b.peripheral.is_some());
    let mut peripheral = Vec::with_capacity(if with_classes { n } else { 0 });
    for (b, body) in frame.bodies.iter().enumerate() {
        // Body counts beyond u32 cannot occur in a scene that fits in memory.
        let id = u32::try_from(b).unwrap_or(u32::MAX);
        for p in &body.positions {
            points.extend_from_slice(&[p.x, p.y, p.z]);
            body_ids.push(id);
            colors.extend_from_slice(&body.color);
        }
        if let (true, Some(flags)) = (with_classes, &body.peripheral) {
            peripheral.extend(flags.iter().map(|&f| u8::from(f)));
        }
    }
    let mut point_data = vec![
        Attribute::scalars("body", 1).with_data(body_ids),
        Attribute::scalars("color", 3).with_data(colors),
    ];
    if with_classes {
        point_data.push(Attribute::scalars("peripheral", 1).with_data(peripheral));
    }
    let vector = |v: &acme_shape::Vector| [v.x, v.y, v.z];
    if let Some(v) = gather(frame, |b| b.fields.velocity.as_ref(), vector) {
        point_data.push(Attribute::vectors("velocity").with_data(v));
    }
    if let Some(v) = gather(frame, |b| b.fields.displacement.as_ref(), vector) {
        point_data.push(Attribute::vectors("displacement").with_data(v));
    }
    if let Some(v) = gather(frame, |b| b.fields.strain.as_ref(), |&x| [x]) {
        point_data.push(Attribute::scalars("strain", 1).with_data(v));
    }
    if let Some(v) = gather(frame, |b| b.fields.damage.as_ref(), |&x| [x]) {
        point_data.push(Attribute::scalars("damage", 1).with_data(v));
    }
    if let Some(v) = gather(
        frame,
        |b| b.fields.stress.as_ref(),
        |s| {
            let [xx, yy, zz, yz, xz, xy] = *s;
            [xx, xy, xz, xy, yy, yz, xz, yz, zz]
        },
    ) {
        point_data.push(Attribute::tensors("stress").with_data(v));
        let vm = gather(frame, |b| b.fields.stress.as_ref(), |s| [von_mises(s)]);
        point_data.push(Attribute::scalars("von_mises", 1).with_data(vm.unwrap_or_default()));
    }
    let n64 = n as u64;
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: format!("acme frame {}", frame.index),
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity: (0..n64).collect(),
                    offsets: (1..=n64).collect(),
                },
                types: vec![CellType::Vertex; n],
            },
            data: Attributes {
                point: point_data,
                cell: Vec::new(),
            },
        }),
    };
    let vtk_error = |message: String| FrameError::Vtk {
        path: path_for_errors.to_path_buf(),
        message,
    };
    let (compressor, level) = match compression {
        VtkCompression::None => (Compressor::None, 0),
        VtkCompression::Zlib => (Compressor::ZLib, ZLIB_LEVEL),
        // vtkio's LZ4 has no levels; any non-zero level turns it on.
        VtkCompression::Lz4 => (Compressor::LZ4, 1),
    };
    let file = vtk
        .try_into_xml_format(compressor, level)
        .map_err(|e| vtk_error(e.to_string()))?;
    let mut bytes = Vec::with_capacity(64 * n + 1024);
    file.write(&mut bytes)
        .map_err(|e| vtk_error(e.to_string()))?;
    Ok(bytes)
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
