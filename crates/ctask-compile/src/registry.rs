//! Names a `.ctask` program may refer to that are implemented in Rust: geometric
//! predicates, goal samplers and primitive planners. The built-ins are registered here the
//! same way an embedding program registers its own (a program declares those with
//! `extern predicate|sampler|planner NAME(params)`).

use ctask_geom::ToolId;
use ctask_robot::config_planning::PlannerFactory;
use ctask_robot::{EntityRef, GeoState, GoalSampler, MotionPlannerKind, Scene};
use std::collections::BTreeMap;
use std::fmt;
use std::rc::Rc;

/// A predicate over a state; `args` are the entities the program passed.
pub type PredicateFn = Rc<dyn Fn(&Scene, &GeoState, &[EntityRef]) -> bool>;

/// Builds a goal sampler for one `poses GROUP from NAME(args)` action.
pub type SamplerFactory = Rc<dyn Fn(&SamplerRequest<'_>) -> Result<Box<dyn GoalSampler>, String>>;

/// What a sampler factory is given.
#[derive(Debug)]
pub struct SamplerRequest<'a> {
    pub scene: &'a Scene,
    /// The robot variables of the group the action moves.
    pub vars: &'a [usize],
    /// The tool frame of the hand on that group, when it has one.
    pub tool: Option<ToolId>,
    /// Positional entity arguments.
    pub entities: Vec<EntityRef>,
    /// Named options, as written.
    pub options: Vec<(String, SamplerArg)>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SamplerArg {
    Entity(EntityRef),
    Number(f64),
    Range(f64, f64),
    Word(String),
}

impl SamplerRequest<'_> {
    pub fn option(&self, name: &str) -> Option<&SamplerArg> {
        self.options.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

/// The registered names.
#[derive(Clone, Default)]
pub struct Registry {
    predicates: BTreeMap<String, PredicateFn>,
    samplers: BTreeMap<String, SamplerFactory>,
    planners: BTreeMap<String, MotionPlannerKind>,
    custom_planners: BTreeMap<String, PlannerFactory>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry")
            .field("predicates", &self.predicates.keys().collect::<Vec<_>>())
            .field("samplers", &self.samplers.keys().collect::<Vec<_>>())
            .field("planners", &self.planners.keys().collect::<Vec<_>>())
            .field(
                "custom_planners",
                &self.custom_planners.keys().collect::<Vec<_>>(),
            )
            .finish()
    }
}

impl Registry {
    /// A registry with ctask's built-in samplers and planners.
    pub fn with_builtins() -> Self {
        let mut r = Registry::default();
        crate::builtins::register(&mut r);
        r
    }

    pub fn predicate(
        &mut self,
        name: impl Into<String>,
        f: impl Fn(&Scene, &GeoState, &[EntityRef]) -> bool + 'static,
    ) -> &mut Self {
        self.predicates.insert(name.into(), Rc::new(f));
        self
    }

    pub fn sampler(
        &mut self,
        name: impl Into<String>,
        f: impl Fn(&SamplerRequest<'_>) -> Result<Box<dyn GoalSampler>, String> + 'static,
    ) -> &mut Self {
        self.samplers.insert(name.into(), Rc::new(f));
        self
    }

    /// Makes a primitive planner available under another name.
    pub fn planner(&mut self, name: impl Into<String>, kind: MotionPlannerKind) -> &mut Self {
        self.planners.insert(name.into(), kind);
        self
    }

    /// Registers a primitive planner implemented in Rust: `make` builds one for each call
    /// (the search gives it the group's state space, its validity checker, the budget and
    /// the seeded generator).
    pub fn planner_fn(
        &mut self,
        name: impl Into<String>,
        make: impl Fn() -> Box<dyn ctask_motion::Planner<ctask_motion::AnySpace>> + 'static,
    ) -> &mut Self {
        let name = name.into();
        self.planners
            .insert(name.clone(), MotionPlannerKind::Custom);
        self.custom_planners.insert(name, std::rc::Rc::new(make));
        self
    }

    /// The factory of a planner registered with [`Registry::planner_fn`].
    pub fn get_custom_planner(&self, name: &str) -> Option<&PlannerFactory> {
        self.custom_planners.get(name)
    }

    pub fn get_sampler(&self, name: &str) -> Option<&SamplerFactory> {
        self.samplers.get(name)
    }

    pub fn get_planner(&self, name: &str) -> Option<MotionPlannerKind> {
        self.planners.get(name).copied()
    }
}

impl ctask_robot::ExternPredicates for Registry {
    fn eval(&self, name: &str, scene: &Scene, s: &GeoState, args: &[EntityRef]) -> Option<bool> {
        self.predicates.get(name).map(|f| f(scene, s, args))
    }
}
