//! A scene: obstacles, each a shape at a fixed pose in the world frame {s}.

use nalgebra::{Matrix4, Vector3};
use parry3d_f64::math::Pose;

use super::pose;
use super::shape::Shape;
use crate::error::Result;
use crate::lie::se3;

/// One obstacle: a shape at `pose` (4×4, in {s}), with its world bounding sphere.
#[derive(Debug, Clone)]
pub struct Obstacle {
    pub shape: Shape,
    pub pose: Matrix4<f64>,
    pub(crate) iso: Pose,
    pub(crate) center: Vector3<f64>,
}

impl Obstacle {
    /// `shape` placed at `pose` (checked to be a rigid transform, argument `pose`).
    pub fn new(shape: Shape, pose: Matrix4<f64>) -> Result<Self> {
        se3::check(&pose, "pose")?;
        let pose = se3::project(&pose);
        let iso = shape.geometry_pose(&pose::from_matrix(&pose));
        let c = shape.bounding_center();
        let center = pose.fixed_view::<3, 3>(0, 0) * c + pose.fixed_view::<3, 1>(0, 3);
        Ok(Obstacle {
            shape,
            pose,
            iso,
            center,
        })
    }

    /// The pose of parry's geometry.
    pub(crate) fn iso(&self) -> &Pose {
        &self.iso
    }
}

/// A number no earlier call returned (from 1; 0 names the empty scene).
pub(crate) fn fresh_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Obstacles in the world frame {s}, in the order they were added (their indices name them in
/// distance results).
#[derive(Debug, Clone, Default)]
pub struct Scene {
    obstacles: Vec<Obstacle>,
    /// Unique to the scene's contents: renewed by every change (clones share it until then),
    /// for caches of bounds computed in it.
    id: u64,
}

impl Scene {
    pub fn new() -> Self {
        Self::default()
    }

    /// Add `shape` at `pose`; returns its index.
    pub fn add(&mut self, shape: Shape, pose: Matrix4<f64>) -> Result<usize> {
        self.obstacles.push(Obstacle::new(shape, pose)?);
        self.id = fresh_id();
        Ok(self.obstacles.len() - 1)
    }

    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Remove every obstacle.
    pub fn clear(&mut self) {
        self.obstacles.clear();
        self.id = 0;
    }

    /// Unique to the scene's contents (see the field).
    pub(crate) fn id(&self) -> u64 {
        self.id
    }
}
