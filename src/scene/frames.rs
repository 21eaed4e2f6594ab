//! Frames of a scene run: a ParaView `.vtp` per frame with the `.pvd` collection, and a failure
//! map PNG per frame (a material map where nothing can fail and there are several materials).

use super::Scene;
use super::validate::Built;
use crate::failure::FailureMode;
use crate::loading::Sample;
use crate::report::{
    Decorations, MapView, Rgb, material_colour, mode_colour, mode_legend, particle_map,
};
use crate::simulation::SimulationView;
use crate::vtk::{Collection, Frame};
use std::path::{Path, PathBuf};

/// Frame writing: VTK files with their `.pvd` collection, and crack-map PNGs.
pub(super) struct Frames<'a> {
    scene: &'a Scene,
    out: &'a Path,
    curve: crate::loading::Curve,
    view: MapView,
}

impl<'a> Frames<'a> {
    pub(super) fn new(scene: &'a Scene, out: &'a Path, built: &Built) -> Self {
        Self {
            scene,
            out,
            curve: built.curve,
            view: frame_view(&built.specimen),
        }
    }

    /// Write the frame of the current state (a `.vtp` listed in `collection`, and a PNG), as
    /// the scene's output settings say; `Err` names the file that could not be written.
    pub(super) fn write(
        &self,
        sim: &dyn SimulationView,
        sample: &Sample,
        collection: &mut Collection,
    ) -> Result<(), (PathBuf, std::io::Error)> {
        let step = sim.steps();
        let frames_dir = self.out.join("frames");
        if self.scene.output.vtk {
            let name = format!("frame_{step:09}.vtp");
            let path = frames_dir.join(&name);
            Frame::of(sim).write(&path).map_err(|e| (path.clone(), e))?;
            collection
                .frames
                .push((sim.time(), format!("frames/{name}")));
            let pvd = self.out.join("series.pvd");
            collection.write(&pvd).map_err(|e| (pvd.clone(), e))?;
        }
        if self.scene.output.png {
            let labels = self.curve.labels();
            let title = format!(
                "{}  step {step}  {} {:.4}",
                self.scene.name,
                labels.y,
                sample.stress * labels.y_scale
            );
            let view = covering(&self.view, sim.positions());
            let ids = sim.material_ids();
            let intact;
            let (legend, colour): (_, Box<dyn Fn(usize) -> Rgb>) = match sim.failure_modes() {
                // Nothing can fail and there are several materials (regions, bodies): colour
                // by material.
                None if ids.iter().any(|&m| m != 0) => {
                    let n = ids.iter().copied().max().unwrap_or(0) as usize + 1;
                    let mut count = vec![0usize; n];
                    for &m in ids {
                        count[m as usize] += 1;
                    }
                    let legend = (0..n)
                        .filter(|&m| count[m] > 0)
                        .map(|m| {
                            (
                                material_colour(m as u16),
                                format!("material {m} ({})", count[m]),
                            )
                        })
                        .collect();
                    (legend, Box::new(|i| material_colour(ids[i])))
                }
                modes => {
                    let modes = match modes {
                        Some(m) => m,
                        None => {
                            intact = vec![FailureMode::Intact; sim.len()];
                            &intact
                        }
                    };
                    (mode_legend(modes), Box::new(|i| mode_colour(modes[i])))
                }
            };
            let img = particle_map(
                sim.positions(),
                &view,
                &title,
                &Decorations {
                    legend,
                    ..Decorations::default()
                },
                colour,
            );
            let path = frames_dir.join(format!("crack_{step:09}.png"));
            img.save(&path).map_err(|e| (path.clone(), e))?;
        }
        Ok(())
    }
}

/// `view`, or where particles have left it (bodies in flight), the box of `view` and the
/// particles with the same margin.
fn covering(view: &MapView, positions: &[crate::Vector]) -> MapView {
    let (lo, hi) = positions
        .iter()
        .fold((view.lo, view.hi), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    if lo == view.lo && hi == view.hi {
        return *view;
    }
    let margin = crate::Vector::splat(2.0 * view.dx + 0.02 * (hi - lo).max_element());
    MapView {
        lo: lo - margin,
        hi: hi + margin,
        ..*view
    }
}

/// The picture window of a specimen (its bounds plus two spacings and 2 % of margin).
fn frame_view(s: &crate::Specimen) -> MapView {
    let dx = s.dx();
    let (lo, hi) = s.bounds();
    let margin = crate::Vector::splat(2.0 * dx + 0.02 * (hi - lo).max_element());
    MapView {
        lo: lo - margin,
        hi: hi + margin,
        width_px: if hi.x - lo.x > hi.y - lo.y { 820 } else { 420 },
        dx,
    }
}
