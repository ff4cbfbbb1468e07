//! VTK output through vtkio: one unstructured grid (`.vtu`) per frame, and the `.pvd` collection
//! index that ParaView reads as a time series. vtkio has no writer for collection files (it
//! knows the data set types only), so the index, a few lines of fixed XML, is written here.

use std::fmt::Write as _;
use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

use crate::{Frame, FrameError};

/// The frame as a VTU file's bytes: every particle a vertex cell, with point data `body` (the
/// body's index, UInt32), `color` (RGB, UInt8 × 3) and, when every body gives particle classes,
/// `peripheral` (UInt8, 1 on the surface). Points are Float64, so positions are exact.
pub(crate) fn vtu_bytes(frame: &Frame, path_for_errors: &Path) -> Result<Vec<u8>, FrameError> {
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
    let mut bytes = Vec::with_capacity(64 * n + 1024);
    vtk.write_xml(&mut bytes).map_err(|e| FrameError::Vtk {
        path: path_for_errors.to_path_buf(),
        message: e.to_string(),
    })?;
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
