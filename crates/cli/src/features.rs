//! `plan features`: the chart's features as GeoJSON, one Feature per S-57 feature.

use std::collections::HashSet;
use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use encroute::export::features_geojson::write_feature_collection;
use encroute::output::AtomicFiles;
use encroute::s57::{Chart, Feature, ObjectClass};

use crate::common::{millis, ChartArgs, Context};
use crate::failure::{Exit, Failure, OrExit};
use encroute::numbers::thousands;

/// Output formats of `plan features`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// An RFC 7946 FeatureCollection.
    Geojson,
}

/// Options of `plan features`.
#[derive(Debug, Args)]
#[command(after_help = "\
Properties of each Feature: RCID, PRIM, GRUP, OBJL, class, AGEN, FIDN, FIDS, LNAM, RVER, cell,
then every attribute by its acronym (enumerations, integers and floats as numbers, lists and
text as strings, e.g. \"3,1\"; null when the chart gives no value). Soundings are a MultiPoint
of [lon, lat, depth]. Coordinates are exact (shortest round-trip decimal).

Examples:
  plan features tests/data/noaa/US4MD81M/US4MD81M.000 > bay.geojson
  plan features tests/data/noaa/US4MD81M/US4MD81M.000 --class DEPARE,LNDARE -o areas.geojson")]
pub struct FeaturesArgs {
    #[command(flatten)]
    charts: ChartArgs,
    /// Only features of these object classes (S-57 acronyms, comma-separated or repeated).
    #[arg(long, value_name = "ACRONYM", value_delimiter = ',')]
    class: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Geojson)]
    format: Format,
    /// Write to this file (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// The classes asked for, checked against the catalogue.
fn classes(names: &[String]) -> Result<Option<HashSet<ObjectClass>>, Failure> {
    if names.is_empty() {
        return Ok(None);
    }
    let mut set = HashSet::new();
    for name in names {
        let acronym = name.trim();
        let class = ObjectClass::from_acronym(acronym)
            .or_else(|| ObjectClass::from_acronym(&acronym.to_ascii_uppercase()))
            .or_else(|| acronym.parse::<u16>().ok().map(ObjectClass))
            .ok_or_else(|| {
                Failure::usage(format!(
                    "unknown object class \"{acronym}\": give S-57 acronyms such as DEPARE or SOUNDG (plan info lists a chart's classes)"
                ))
            })?;
        set.insert(class);
    }
    Ok(Some(set))
}

fn write(
    out: &mut dyn Write,
    chart: &Chart,
    only: Option<&HashSet<ObjectClass>>,
) -> std::io::Result<usize> {
    let mut n = 0usize;
    let selected = chart
        .features
        .iter()
        .filter(|f: &&Feature| only.is_none_or(|s| s.contains(&f.objl)))
        .inspect(|_| n += 1);
    write_feature_collection(out, chart, selected)?;
    Ok(n)
}

/// Runs `plan features`.
pub fn run(args: &FeaturesArgs, ctx: &Context) -> Result<(), Failure> {
    let Format::Geojson = args.format;
    let only = classes(&args.class)?;
    let opened = args.charts.open(ctx)?;
    let chart = &opened.chart;
    let start = std::time::Instant::now();
    let written = match &args.output {
        Some(path) => {
            let mut n = 0;
            let mut files = AtomicFiles::protecting(&args.charts.inputs());
            files
                .write(path, |w| {
                    n = write(w, chart, only.as_ref())?;
                    Ok(())
                })
                .and_then(|()| files.commit())
                .or_exit(Exit::Output)?;
            n
        }
        None => {
            let mut out = std::io::BufWriter::with_capacity(1 << 18, crate::stdout::stdout());
            let n = write(&mut out, chart, only.as_ref())
                .and_then(|n| out.flush().map(|()| n))
                .or_exit(Exit::Output)?;
            n
        }
    };
    ctx.note(format!(
        "{} features of {} cell(s): decoded in {}, written in {}{}",
        thousands(written),
        chart.cells.len(),
        millis(opened.elapsed),
        millis(start.elapsed()),
        args.output
            .as_ref()
            .map_or_else(String::new, |p| format!(" to {}", p.display()))
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_are_checked() {
        let set = classes(&["DEPARE".into(), "soundg".into(), "42".into()])
            .unwrap()
            .unwrap();
        assert_eq!(set.len(), 2);
        assert!(set.contains(&ObjectClass::SOUNDG));
        let err = classes(&["DEPAREX".into()]).unwrap_err();
        assert_eq!(err.exit, Exit::Usage);
        assert!(err.to_string().contains("\"DEPAREX\""));
        assert!(classes(&[]).unwrap().is_none());
    }
}
