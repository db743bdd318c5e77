//! The side table of an instantiated hierarchy: for every action id, its path-like name,
//! what kind of action it is, the `.ctask` span it was compiled from and its parent, so
//! runtime reports and the graph printer point back at the source.

use ctask_core::{ActionId, ActionTable};
use ctask_syntax::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub name: String,
    pub kind: &'static str,
    pub span: Span,
    pub parent: Option<ActionId>,
}

#[derive(Clone, Debug, Default)]
pub struct Nodes {
    pub nodes: Vec<Node>,
    table: ActionTable,
    name_bytes: usize,
}

impl Nodes {
    pub fn add(
        &mut self,
        name: String,
        kind: &'static str,
        span: Span,
        parent: Option<ActionId>,
    ) -> ActionId {
        self.name_bytes += name.len();
        let id = self.table.register(name.clone());
        self.nodes.push(Node {
            name,
            kind,
            span,
            parent,
        });
        id
    }

    /// The bytes of all the names added so far.
    pub fn name_bytes(&self) -> usize {
        self.name_bytes
    }

    pub fn get(&self, id: ActionId) -> Option<&Node> {
        self.nodes.get(id.0 as usize)
    }

    pub fn name(&self, id: ActionId) -> &str {
        self.table.name(id)
    }

    pub fn children(&self, id: ActionId) -> impl Iterator<Item = ActionId> + '_ {
        self.nodes
            .iter()
            .enumerate()
            .filter(move |(_, n)| n.parent == Some(id))
            .map(|(i, _)| ActionId(i as u32))
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}
