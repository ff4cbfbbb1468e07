//! `acme render`: the plain-text frames of a run drawn as PNG pictures (and an animated GIF),
//! coloured by body or by a physical field, one colour scale for the whole run.

use std::path::{Path, PathBuf};

use acme::io::{
    ColorBy, Frame, FrameFormats, FrameOptions, FrameWriter, GifOptions, PngOptions, View,
    read_plain_frame,
};

use crate::CliResult;

/// `acme render`.
#[derive(clap::Args, Debug)]
pub(crate) struct RenderArgs {
    /// A run's output directory (its plain-text frames, frame_NNNNNN.txt, are drawn).
    dir: PathBuf,
    /// Where the pictures go (default: DIR/render); replaced if it holds earlier ones.
    #[arg(long)]
    out: Option<PathBuf>,
    /// What colours the particles: body, speed, displacement, strain, damage or stress.
    #[arg(long, default_value = "body", value_parser = parse_color)]
    color: ColorBy,
    /// Also write frames.gif, an animation of every frame.
    #[arg(long)]
    gif: bool,
    /// Picture width in pixels.
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// Picture height in pixels.
    #[arg(long, default_value_t = 600)]
    height: u32,
    /// Viewing direction: auto, xy, xz, yz or oblique.
    #[arg(long, default_value = "auto", value_parser = parse_view)]
    view: View,
}

fn parse_color(s: &str) -> Result<ColorBy, String> {
    s.parse::<ColorBy>().map_err(|e| e.to_string())
}

fn parse_view(s: &str) -> Result<View, String> {
    match s {
        "auto" => Ok(View::Auto),
        "xy" => Ok(View::Xy),
        "xz" => Ok(View::Xz),
        "yz" => Ok(View::Yz),
        "oblique" => Ok(View::Oblique),
        other => Err(format!(
            "unknown view `{other}`: expected auto, xy, xz, yz or oblique"
        )),
    }
}

/// The plain frames in `dir`, by index.
pub(crate) fn plain_frames(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let listing = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut frames: Vec<PathBuf> = listing
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                n.strip_prefix("frame_")
                    .and_then(|r| r.strip_suffix(".txt"))
                    .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
            })
        })
        .collect();
    frames.sort();
    if frames.is_empty() {
        return Err(format!(
            "{} holds no plain-text frames (frame_NNNNNN.txt): run with frames in the plain \
             format, the default",
            dir.display()
        ));
    }
    Ok(frames)
}

pub(crate) fn render(args: &RenderArgs) -> CliResult {
    let paths = plain_frames(&args.dir)?;
    let frames: Vec<Frame> = paths
        .iter()
        .map(|p| read_plain_frame(p))
        .collect::<Result<_, _>>()?;
    // One colour scale for the whole run, so that the pictures compare.
    let mut range: Option<(f64, f64)> = None;
    for frame in &frames {
        if let Some((lo, hi)) = args.color.range(frame)? {
            range = Some(range.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
        }
    }
    let picture = PngOptions {
        color_range: range,
        ..PngOptions::new(args.width, args.height, args.view).colored_by(args.color)
    };
    let out = args.out.clone().unwrap_or_else(|| args.dir.join("render"));
    let formats = FrameFormats {
        plain: false,
        vtk: false,
        png: Some(picture),
        gif: args.gif.then(|| GifOptions {
            render: PngOptions {
                width: (args.width / 2).max(1),
                height: (args.height / 2).max(1),
                ..picture
            },
            ..GifOptions::default()
        }),
        ..FrameFormats::default()
    };
    let mut writer = FrameWriter::create(
        &out,
        FrameOptions {
            formats,
            overwrite: true,
            no_sync: true,
        },
    )?;
    for frame in &frames {
        writer.write(frame)?;
    }
    let summary = writer.finish()?;
    println!(
        "{} pictures coloured by {} in {}",
        summary.frames_written,
        args.color.name(),
        out.display()
    );
    if let Some(gif) = &summary.gif {
        println!("animation: {}", gif.display());
    }
    Ok(())
}
