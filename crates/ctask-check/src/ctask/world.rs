//! Worlds: robot placements and entities with shapes and poses, objects placed on surfaces;
//! or the gate traversal toy world.

use ctask_syntax::ctask::ast;
use ctask_syntax::pddl::hash::FastMap;
use ctask_syntax::{Diagnostic, Span};

use super::{Checker, DefKind, codes};
use crate::model::*;

impl Checker<'_> {
    pub(super) fn world(&mut self, w: &ast::World, _span: Span) {
        let kind = match &w.kind {
            ast::WorldKind::Gates(fields, span) => WorldKind::Gates(self.gates(fields, *span)),
            ast::WorldKind::Scene(parts) => WorldKind::Scene(self.scene(parts)),
        };
        self.model.worlds.push(World {
            name: w.name.text.to_string(),
            span: w.name.span,
            kind,
        });
    }

    fn gates(&mut self, fields: &[ast::Field], span: Span) -> GateWorld {
        // Defaults are the thesis' values (../shared/benchmarks/gates/README.md).
        let mut g = GateWorld {
            walls: 3,
            gates: 3,
            open: 0.2,
            step: 0.3,
            dirichlet: 1.0,
            seed: 0,
            span,
        };
        let mut has_walls = false;
        const FIELDS: [&str; 6] = ["walls", "gates", "open", "step", "dirichlet", "seed"];
        for f in fields {
            let ast::Value::Number(n) = &f.value else {
                if FIELDS.contains(&f.name.text.as_str()) {
                    self.push(Diagnostic::error(
                        codes::WRONG_VALUE,
                        format!("expected a number, found {}", f.value.describe()),
                        f.value.span(),
                    ));
                } else {
                    self.unknown(codes::UNKNOWN_FIELD, "gate world field", &f.name, FIELDS);
                }
                continue;
            };
            if f.name.text == "walls" {
                has_walls = true;
            }
            let v = self.quantity(n, super::values::Quantity::Plain);
            let whole = v.fract() == 0.0 && v >= 0.0 && v <= u32::MAX as f64;
            let bad = |c: &mut Self, msg: &str| {
                c.push(Diagnostic::error(
                    codes::OUT_OF_RANGE,
                    msg.to_string(),
                    n.span,
                ))
            };
            match f.name.text.as_str() {
                "walls" | "gates" | "seed" if !whole => {
                    bad(self, &format!("`{}` must be a whole number", f.name.text))
                }
                "walls" | "gates" if v < 1.0 => {
                    bad(self, &format!("`{}` must be at least 1", f.name.text))
                }
                "walls" => g.walls = v as u32,
                "gates" => g.gates = v as u32,
                "seed" => g.seed = v as u64,
                "open" if !(v > 0.0 && v < 1.0) => bad(
                    self,
                    "`open` is the open fraction of a wall: between 0 and 1",
                ),
                "open" => g.open = v,
                "step" if v <= 0.0 => bad(self, "`step` must be positive"),
                "step" => g.step = v,
                "dirichlet" if v <= 0.0 => bad(self, "`dirichlet` (α) must be positive"),
                "dirichlet" => g.dirichlet = v,
                _ => self.unknown(codes::UNKNOWN_FIELD, "gate world field", &f.name, FIELDS),
            }
        }
        if !has_walls {
            self.push(
                Diagnostic::error(codes::MISSING, "a gate world needs `walls`", span)
                    .with_hint("for example `gate_traversal { walls: 8 }`"),
            );
        }
        g
    }

    fn scene(&mut self, parts: &[ast::WorldPart]) -> Scene {
        let mut scene = Scene::default();
        let mut robot_span: Option<Span> = None;
        // Entities first, so that placements can refer to surfaces defined later.
        let defs: Vec<&ast::EntityDef> = parts
            .iter()
            .filter_map(|p| match p {
                ast::WorldPart::Entity(e) => Some(e),
                ast::WorldPart::Robot(..) | ast::WorldPart::NoFloor(_) => None,
            })
            .collect();
        // The floor is the plane z = 0 unless the world says `floor none`.
        let mut no_floor: Option<Span> = None;
        for p in parts {
            if let ast::WorldPart::NoFloor(span) = p {
                if let Some(first) = no_floor {
                    self.push(
                        Diagnostic::warning(codes::DUPLICATE, "`floor none` is said twice", *span)
                            .with_label(first, "first said here"),
                    );
                }
                no_floor.get_or_insert(*span);
            }
        }
        scene.floor = no_floor.is_none().then_some(0.0);
        let mut names: Vec<&str> = Vec::with_capacity(defs.len());
        // Each name's first entity: a generated world may have thousands.
        let mut index: FastMap<&str, usize> = FastMap::default();
        for (k, e) in defs.iter().enumerate() {
            if let Some(&i) = index.get(e.name.text.as_str()) {
                let first = defs[i].name.span;
                self.defined_twice(
                    format!(
                        "the entity `{}` is defined twice in this world",
                        e.name.text
                    ),
                    e.name.span,
                    first,
                );
            } else {
                index.insert(&e.name.text, k);
            }
            names.push(&e.name.text);
        }
        // Placement on another entity needs that entity's pose first; resolve in passes so
        // that order in the file does not matter, and report what never resolves (cycles).
        let mut poses: Vec<Option<Pose>> = vec![None; defs.len()];
        let shapes: Vec<Shape> = defs.iter().map(|e| self.shape(&e.shape)).collect();
        let mut on: Vec<Option<EntityId>> = vec![None; defs.len()];
        for (i, e) in defs.iter().enumerate() {
            if let ast::Placement::At(at) = &e.placement {
                poses[i] = Some(self.pose(at, &[3]));
            }
        }
        // Each entity placed on another is placed after its support: follow the supports
        // from an unplaced entity to a placed one, then place back along the way. Every
        // entity is walked once; a walk that meets itself is a cycle, one that meets an
        // earlier walk's dead end or an unknown name places nothing.
        let support = |i: usize| match &defs[i].placement {
            ast::Placement::On(s, at) => index.get(s.text.as_str()).map(|&j| (s, at, j)),
            ast::Placement::At(_) => None,
        };
        let mut walked = vec![usize::MAX; defs.len()];
        let mut in_cycle = vec![false; defs.len()];
        let mut path: Vec<usize> = Vec::new();
        for first in 0..defs.len() {
            path.clear();
            let mut i = first;
            let mut closed = false;
            while poses[i].is_none() {
                if walked[i] != usize::MAX {
                    closed = walked[i] == first;
                    break;
                }
                walked[i] = first;
                path.push(i);
                match support(i) {
                    Some((_, _, j)) => i = j,
                    None => break,
                }
            }
            if closed {
                // The walk came back to `i`: it and the entities after it on the way form a
                // cycle (the first ones merely rest on it).
                let from = path.iter().position(|&k| k == i).unwrap_or(0);
                for &k in &path[from..] {
                    in_cycle[k] = true;
                }
            }
            for &k in path.iter().rev() {
                let Some((s, at, j)) = support(k) else { break };
                let Some(sp) = poses[j] else { break };
                let e = defs[k];
                poses[k] = Some(self.place_on(e, s, at, defs[j], &shapes[j], sp, &shapes[k]));
                on[k] = Some(EntityId::from_idx(j));
            }
        }
        for (i, e) in defs.iter().enumerate() {
            if poses[i].is_some() {
                continue;
            }
            if let ast::Placement::On(s, _) = &e.placement {
                if in_cycle[i] {
                    self.push(Diagnostic::error(
                        codes::CYCLE,
                        format!(
                            "`{}` is placed on `{}`, which is placed on it in turn",
                            e.name.text, s.text
                        ),
                        s.span,
                    ));
                } else if !index.contains_key(s.text.as_str()) {
                    self.unknown(codes::UNKNOWN_ENTITY, "surface", s, names.iter().copied());
                }
            }
        }
        for (i, e) in defs.iter().enumerate() {
            let kind = e.kind;
            let class = e.class.as_ref().map(|c| c.text.to_string());
            if let Some(c) = &e.class
                && (EntityKind::of(&c.text).is_some() || c.text == "entity")
            {
                self.push(Diagnostic::error(
                    codes::DUPLICATE,
                    format!("`{}` is an entity kind and cannot be a class", c.text),
                    c.span,
                ));
            }
            scene.entities.push(Entity {
                name: e.name.text.to_string(),
                kind,
                class,
                shape: shapes[i].clone(),
                pose: poses[i].unwrap_or(Pose::IDENTITY),
                on: on[i],
                span: e.name.span,
            });
        }
        let resolved: Vec<bool> = poses.iter().map(Option::is_some).collect();
        // A position written with too few numbers has had its error; its zeros are no height.
        let written: Vec<bool> = defs
            .iter()
            .map(|e| match &e.placement {
                ast::Placement::At(at) => at.position.items.len() == 3,
                ast::Placement::On(..) => true,
            })
            .collect();
        self.check_placements(&scene.entities, &resolved, scene.floor, &written);
        for p in parts {
            let ast::WorldPart::Robot(name, at, config, span) = p else {
                continue;
            };
            let Some(def) = self.lookup(name, &[DefKind::Robot], "robot", &[]) else {
                continue;
            };
            if let Some(first) = robot_span {
                self.push(
                    Diagnostic::warning(
                        codes::DUPLICATE,
                        "a second robot in one world: tasks move the first one",
                        *span,
                    )
                    .with_label(first, "the first robot"),
                );
            }
            robot_span.get_or_insert(*span);
            let (mut x, mut y, mut z, mut yaw) = (0.0, 0.0, 0.0, 0.0);
            if let Some(at) = at {
                let t = self.position(&at.position, &[2, 3]);
                x = t[0];
                y = t[1];
                z = t[2];
                if let Some((r, _)) = &at.rotation {
                    yaw = self.rotation(r, t, true).yaw();
                }
            }
            if let (Some(floor), Some(at)) = (scene.floor, at)
                && z < floor
            {
                self.push(
                    Diagnostic::error(
                        codes::OUT_OF_LIMITS,
                        format!(
                            "the robot `{}` stands {:.1} mm below the floor",
                            name.text,
                            (floor - z) * 1000.0
                        ),
                        at.position.span,
                    )
                    .with_hint("raise it; a world without a floor says `floor none`"),
                );
            }
            let robot = RobotId::from_idx(def.index);
            if let Some(b) = self
                .model
                .robots
                .get(def.index)
                .and_then(|r| r.base.as_ref())
                && let Some(at) = at
                && (!b.x.contains(x) || !b.y.contains(y))
            {
                self.push(Diagnostic::error(
                    codes::OUT_OF_LIMITS,
                    format!("the robot starts at ({x}, {y}), outside its base's bounds"),
                    at.position.span,
                ));
            }
            let config = config
                .as_ref()
                .and_then(|c| self.start_config(def.index, c));
            scene.robots.push(RobotPlacement {
                robot,
                x,
                y,
                z,
                yaw,
                config,
                span: *span,
            });
        }
        scene
    }

    /// The named configuration a robot starts in: the first of that name among its groups'.
    fn start_config(&mut self, robot: usize, name: &ast::Ident) -> Option<(GroupId, Vec<f64>)> {
        let r = self.model.robots.get(robot)?;
        if let Some(c) = r.configs.iter().find(|c| c.name == name.text) {
            return Some((c.group, c.values.clone()));
        }
        let container = format!("the robot `{}`", r.name);
        let cands: Vec<String> = r.configs.iter().map(|c| c.name.clone()).collect();
        let cands: Vec<&str> = cands.iter().map(String::as_str).collect();
        self.unknown_in(
            codes::UNKNOWN_ROBOT_PART,
            &container,
            "configuration",
            name,
            cands,
        );
        None
    }

    /// The world pose of an entity placed `on` a surface at `(x, y)` from the surface's
    /// top centre, turned by the surface's yaw plus its own; its bottom touches the top.
    #[allow(clippy::too_many_arguments)]
    fn place_on(
        &mut self,
        e: &ast::EntityDef,
        s: &ast::Ident,
        at: &ast::At,
        support: &ast::EntityDef,
        support_shape: &Shape,
        support_pose: Pose,
        shape: &Shape,
    ) -> Pose {
        if !matches!(
            support.kind,
            ast::EntityKind::Surface | ast::EntityKind::Object
        ) {
            self.push(
                Diagnostic::error(
                    codes::WRONG_TYPE,
                    format!(
                        "`{}` is {} {}; things are placed on surfaces and objects",
                        s.text,
                        if support.kind == ast::EntityKind::Obstacle {
                            "an"
                        } else {
                            "a"
                        },
                        support.kind.as_str()
                    ),
                    s.span,
                )
                .with_label(support.name.span, "defined here"),
            );
        }
        let t = self.position(&at.position, &[2]);
        let local_yaw = match &at.rotation {
            Some((r, _)) => self.rotation(r, t, true).yaw(),
            None => 0.0,
        };
        let (hx, hy) = match *support_shape {
            Shape::Box { size } => (size[0] / 2.0, size[1] / 2.0),
            Shape::Cylinder { radius, .. } | Shape::Sphere { radius } => (radius, radius),
            Shape::Capsule { radius, .. } => (radius, radius),
            Shape::Hull { ref points } => points.iter().fold((0.0, 0.0), |(x, y), p| {
                (f64::max(x, p[0].abs()), f64::max(y, p[1].abs()))
            }),
        };
        if t[0].abs() > hx + 1e-9 || t[1].abs() > hy + 1e-9 {
            self.push(
                Diagnostic::error(
                    codes::OFF_SURFACE,
                    format!(
                        "`{}` is placed beside the top of `{}`, with nothing to stand on (the top spans ±{hx}, ±{hy})",
                        e.name.text, s.text
                    ),
                    at.position.span,
                )
                .with_hint("positions on a surface are measured from the centre of its top"),
            );
        }
        let z = support_shape.half_height() + shape.half_height();
        let local = Pose::from_rpy([t[0], t[1], z], 0.0, 0.0, local_yaw);
        support_pose.compose(&local)
    }
}
