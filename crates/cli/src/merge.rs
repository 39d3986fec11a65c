//! `illum merge`: reassemble the parts that `illum render --region / --tile / --spp-range`
//! wrote (on one machine or a farm) into the image a single run makes, bit for bit.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use illum_core::Color;
use illum_imageio::Transfer;
use illum_pathtrace::{Assembly, Part, PartHeader, Region};

use crate::farm::{is_part, read_part};
use crate::info::plural;
use crate::signals;

/// `illum merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Part files (.illumpart) of one render: tiles or regions, sample ranges, checkpoints.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// The image to write (.png or .exr), or a part of the whole image (.illumpart) to merge
    /// again later. An existing file is replaced only once the new one is complete.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Encode PNG with the sRGB transfer function.
    #[arg(long)]
    pub srgb: bool,
}

/// Runs `illum merge`.
pub fn merge(args: &MergeArgs, quiet: bool) -> Result<()> {
    let part_out = is_part(&args.output);
    if part_out {
        crate::check_writable(&args.output)?;
    } else {
        crate::check_output(&args.output)?;
    }
    signals::install()?;
    let mut assembly = Assembly::new();
    let mut first: Option<PartHeader> = None;
    for path in &args.parts {
        let part = read_part(path)?;
        assembly.add(&path.display().to_string(), &part)?;
        first.get_or_insert(part.header);
    }
    let (acc, spp) = assembly.finish().with_context(|| format!("cannot merge {}", plural(args.parts.len(), "part")))?;
    if part_out {
        let first = first.expect("a finished assembly had parts");
        let header =
            PartHeader { region: Region::full(acc.width(), acc.height()), samples: 0..spp, tile: None, ..first };
        let bytes = crate::farm::part_bytes(&Part { header, accumulator: acc.clone() });
        signals::write_bytes(&args.output, &bytes)?;
    } else {
        // Every pixel holds samples (`finish` checked), so the colour for empty ones is unused.
        let image = acc.to_image(Color::BLACK);
        let transfer = if args.srgb { Transfer::Srgb } else { Transfer::Identity };
        signals::save_image(&image, &args.output, transfer)?;
    }
    if !quiet {
        eprintln!(
            "merged {} into {}x{}, {spp} samples per pixel -> {}",
            plural(args.parts.len(), "part"),
            acc.width(),
            acc.height(),
            args.output.display()
        );
    }
    Ok(())
}
