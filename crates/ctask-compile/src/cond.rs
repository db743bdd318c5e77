//! Conditions of the model (with parameters, user predicates and PDDL bindings) become
//! plain [`GeoCond`] trees over the task's entities: parameters are substituted, user
//! predicates and bound PDDL predicates are expanded in place.

use crate::index::NameIndex;
use ctask_check::model::{self, Cond, Model, Selector, Term};
use ctask_robot::{BuiltinPred, EntityRef, GeoCond, Measure, Scene};

/// How deep user predicates may expand into each other (the checker rejects cycles; this
/// bounds the work regardless).
const MAX_DEPTH: u32 = 64;

/// The most terms one condition may expand into. Predicates that use the one before them
/// several times grow exponentially with the chain (twenty of them, each using the last
/// twice, are a million terms from a few lines); real conditions have tens.
pub const MAX_COND_TERMS: usize = 100_000;

/// Looks names up in a task's scene.
#[derive(Debug)]
pub struct Names<'a> {
    pub model: &'a Model,
    pub scene: &'a Scene,
    pub robot: Option<&'a model::Robot>,
    pub index: &'a NameIndex,
    /// The task's world, whose entities `any` and the quantifiers range over.
    pub world: &'a model::World,
}

/// The entity names bound to the parameters of the definition being compiled.
pub type Env = [String];

impl Names<'_> {
    pub fn term(&self, t: &Term, env: &Env) -> Result<String, String> {
        match t {
            Term::Param(p) => env
                .get(p.idx())
                .cloned()
                .ok_or_else(|| "a parameter without a value".to_string()),
            Term::Entity(n) => Ok(n.clone()),
            Term::Any(_) | Term::AnyWhere(_) => Err("`any` is not allowed here".into()),
        }
    }

    /// The entities a selector covers, in world order.
    pub fn select(&self, s: &Selector) -> Vec<String> {
        let Some(sc) = self.world.scene() else {
            return Vec::new();
        };
        sc.entities
            .iter()
            .filter(|e| match s {
                Selector::Kind(k) => e.kind == *k,
                Selector::Class(c) => e.class.as_deref() == Some(c.as_str()),
                Selector::Names(n) => n.contains(&e.name),
            })
            .map(|e| e.name.clone())
            .collect()
    }

    pub fn entity(&self, name: &str) -> Result<EntityRef, String> {
        self.index
            .entities
            .get(name)
            .copied()
            .ok_or_else(|| format!("`{name}` is not an entity of this world"))
    }

    fn hand(&self, name: &str) -> Result<ctask_geom::HandId, String> {
        self.index
            .scene_hands
            .get(name)
            .copied()
            .ok_or_else(|| format!("`{name}` is not a hand of the robot"))
    }

    pub fn cond(&self, c: &Cond, env: &Env) -> Result<GeoCond, String> {
        let left = std::cell::Cell::new(MAX_COND_TERMS);
        self.cond_at(c, env, 0, &left)
    }

    fn cond_at(
        &self,
        c: &Cond,
        env: &Env,
        depth: u32,
        left: &std::cell::Cell<usize>,
    ) -> Result<GeoCond, String> {
        if depth > MAX_DEPTH {
            return Err("predicates expand into each other too deeply".into());
        }
        if left.get() == 0 {
            return Err(format!(
                "a condition expands to more than {MAX_COND_TERMS} terms (predicates that use each other many times)"
            ));
        }
        left.set(left.get() - 1);
        let names = |args: &[Term]| -> Result<Vec<String>, String> {
            args.iter().map(|a| self.term(a, env)).collect()
        };
        Ok(match c {
            Cond::True => GeoCond::True,
            Cond::False => GeoCond::False,
            Cond::Builtin { name, args } => {
                let pred = BuiltinPred::by_name(name)
                    .ok_or_else(|| format!("the runtime has no predicate `{name}`"))?;
                let args = names(args)?;
                // A trailing argument that names a hand selects it.
                let (hand, ents) = match args.split_last() {
                    Some((last, rest)) if !self.index.entities.contains_key(last.as_str()) => {
                        (Some(self.hand(last)?), rest.to_vec())
                    }
                    _ => (None, args),
                };
                let args = ents
                    .iter()
                    .map(|n| self.entity(n))
                    .collect::<Result<_, _>>()?;
                GeoCond::Pred {
                    name: pred,
                    args,
                    hand,
                }
            }
            Cond::Compare {
                measure,
                args,
                op,
                value,
            } => {
                let m = Measure::by_name(measure)
                    .ok_or_else(|| format!("the runtime has no measure `{measure}`"))?;
                let args = names(args)?;
                let [a, b] = &args[..] else {
                    return Err(format!("`{measure}` takes two arguments"));
                };
                GeoCond::Compare {
                    measure: m,
                    a: self.entity(a)?,
                    b: self.entity(b)?,
                    op: *op,
                    value: *value,
                }
            }
            Cond::User { pred, args } => {
                let def = &self.model.predicates[pred.idx()];
                let inner = names(args)?;
                self.cond_at(&def.body, &inner, depth + 1, left)?
            }
            Cond::Bound { domain, pred, args } => {
                let d = &self.model.domains[domain.idx()];
                let b = d
                    .binding
                    .as_ref()
                    .ok_or_else(|| format!("the domain `{}` has no binding", d.name))?;
                let pb = b
                    .predicates
                    .iter()
                    .find(|p| p.pred == *pred)
                    .ok_or_else(|| "a PDDL predicate without a binding".to_string())?;
                let inner = names(args)?;
                self.cond_at(&pb.cond, &inner, depth + 1, left)?
            }
            Cond::Fact { fact, args } => {
                GeoCond::Fact(fact_text(&self.model.facts[fact.idx()].name, &names(args)?))
            }
            Cond::Extern { ext, args } => GeoCond::Extern {
                name: self.model.externs[ext.idx()].name.clone(),
                args: names(args)?
                    .iter()
                    .map(|n| self.entity(n))
                    .collect::<Result<_, _>>()?,
            },
            Cond::Not(c) => GeoCond::Not(Box::new(self.cond_at(c, env, depth + 1, left)?)),
            Cond::And(cs) => GeoCond::And(
                cs.iter()
                    .map(|c| self.cond_at(c, env, depth + 1, left))
                    .collect::<Result<_, _>>()?,
            ),
            Cond::Or(cs) => GeoCond::Or(
                cs.iter()
                    .map(|c| self.cond_at(c, env, depth + 1, left))
                    .collect::<Result<_, _>>()?,
            ),
            // A quantifier over the world's entities is the conjunction (or disjunction) of
            // its body for each of them: the world is fixed, so this is its meaning.
            Cond::Quant(q) => {
                if q.var.idx() != env.len() {
                    return Err("a quantifier's variable out of order".into());
                }
                let mut inner = env.to_vec();
                inner.push(String::new());
                let mut parts = Vec::new();
                for e in self.select(&q.over) {
                    inner[env.len()] = e;
                    parts.push(self.cond_at(&q.body, &inner, depth + 1, left)?);
                }
                if q.all {
                    GeoCond::And(parts)
                } else {
                    GeoCond::Or(parts)
                }
            }
        })
    }
}

/// How a fact with arguments is written in a state's fact set: `name(a, b)`.
pub fn fact_text(name: &str, args: &[String]) -> String {
    if args.is_empty() {
        name.to_string()
    } else {
        format!("{name}({})", args.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use ctask_robot::{BuiltinPred, Measure};

    /// The robot domain names its predicates and measures on its own; every name is one the
    /// checker knows, with the arity it declares, so no checked condition fails to compile.
    #[test]
    fn the_robot_domain_implements_the_checkers_built_ins() {
        for p in BuiltinPred::ALL {
            let b = ctask_check::ctask::builtins::predicate(p.name()).expect("a checker built-in");
            assert!(!b.measure);
            let entities = b.params.iter().filter(|(n, _)| *n != "hand").count();
            assert_eq!(entities, p.arity(), "{}", p.name());
        }
        for m in Measure::ALL {
            let b = ctask_check::ctask::builtins::predicate(m.name()).expect("a checker built-in");
            assert!(b.measure);
        }
    }
}
