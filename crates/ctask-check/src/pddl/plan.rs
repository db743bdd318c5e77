//! Reading IPC plan files: one `(action arg …)` per step, `;` comments, any layout.

use ctask_strips::{LiftedTask, ObjectId, PlanStep, TypeId};
use ctask_syntax::pddl::{Diags, TokenKind, tokenize};
use ctask_syntax::{Diagnostic, FileId, Span};

use super::codes;

/// Blanks out the decorations other planners put around steps — a leading `12:` or
/// `12.000:` and a trailing `[1]` or `[1.000]` — keeping every byte offset, so plans in that
/// style read as plain IPC plans and spans still point into the original text.
fn mask_timestamps(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let code_end = line.find(';').unwrap_or(line.len());
        let (code, comment) = line.split_at(code_end);
        let mut chars: Vec<char> = code.chars().collect();
        // `N:` or `N.M:` before the first `(`.
        let lead = chars.iter().take_while(|c| c.is_whitespace()).count();
        let digits = chars[lead..]
            .iter()
            .take_while(|c| c.is_ascii_digit() || **c == '.')
            .count();
        if digits > 0 && chars.get(lead + digits) == Some(&':') {
            for c in &mut chars[lead..=lead + digits] {
                *c = ' ';
            }
        }
        // `[cost]` after the last `)`.
        if let Some(close) = chars.iter().rposition(|c| *c == ')') {
            let rest: String = chars[close + 1..].iter().collect();
            let t = rest.trim();
            if t.starts_with('[')
                && t.ends_with(']')
                && t[1..t.len() - 1]
                    .chars()
                    .all(|c| c.is_ascii_digit() || c == '.')
            {
                for c in &mut chars[close + 1..] {
                    if !c.is_whitespace() {
                        *c = ' ';
                    }
                }
            }
        }
        out.extend(chars);
        out.push_str(comment);
    }
    out
}

/// Reads a plan for `task` from `text`. Names are case-insensitive. Unknown actions, wrong
/// argument counts, unknown objects and objects of the wrong type are reported with their
/// spans; the plan is returned only when every step is valid in that sense (whether it is
/// applicable is the validator's question).
pub fn parse_plan(
    file: FileId,
    text: &str,
    task: &LiftedTask,
) -> (Option<Vec<PlanStep>>, Vec<Diagnostic>) {
    let masked = mask_timestamps(text);
    let (tokens, lexed) = tokenize(file, &masked, 0..masked.len());
    // At most MAX_DIAGNOSTICS are kept: a file of a million `(` is two million problems.
    let mut diags = Diags::new();
    let lexed_clean = lexed.is_empty();
    for d in lexed {
        diags.push(d);
    }
    // Each object type's ancestors, found at its first use: a domain may declare a chain
    // of thousands of types that no plan step touches.
    let mut ancestors: std::collections::HashMap<TypeId, Vec<TypeId>> =
        std::collections::HashMap::new();
    let mut steps = Vec::new();
    let mut ok = lexed_clean;
    let mut i = 0;
    let slice = |s: Span| text[s.range()].to_ascii_lowercase();
    while i < tokens.len() {
        let open = tokens[i];
        if open.kind != TokenKind::LParen {
            diags.push(Diagnostic::error(
                codes::PLAN_SYNTAX,
                format!(
                    "expected `(` starting a plan step, found `{}`",
                    &text[open.span.range()]
                ),
                open.span,
            ));
            ok = false;
            // Skip to the next step so that one stray token gives one diagnostic.
            while i < tokens.len() && tokens[i].kind != TokenKind::LParen {
                i += 1;
            }
            continue;
        }
        i += 1;
        let mut words = Vec::new();
        let mut closed = None;
        while i < tokens.len() {
            let t = tokens[i];
            match t.kind {
                TokenKind::RParen => {
                    closed = Some(t.span);
                    i += 1;
                    break;
                }
                TokenKind::Name => words.push(t.span),
                TokenKind::LParen => break,
                _ => {
                    diags.push(Diagnostic::error(
                        codes::PLAN_SYNTAX,
                        format!(
                            "expected an action or object name, found `{}`",
                            &text[t.span.range()]
                        ),
                        t.span,
                    ));
                    ok = false;
                }
            }
            i += 1;
        }
        if closed.is_none() {
            diags.push(Diagnostic::error(
                codes::PLAN_SYNTAX,
                "this plan step has no `)`",
                open.span,
            ));
            ok = false;
        }
        let Some((&name, args)) = words.split_first() else {
            diags.push(Diagnostic::error(
                codes::PLAN_SYNTAX,
                "a plan step needs an action name",
                open.span,
            ));
            ok = false;
            continue;
        };
        let action_name = slice(name);
        let Some(action) = task.action_named(&action_name) else {
            let mut d = Diagnostic::error(
                codes::PLAN_UNKNOWN_ACTION,
                format!("unknown action `{action_name}`"),
                name,
            );
            if let Some(s) = ctask_syntax::pddl::suggest::did_you_mean(
                &action_name,
                task.actions.iter().map(|a| a.name.as_str()),
            ) {
                d = d.with_suggestion(name, s);
            }
            diags.push(d);
            ok = false;
            continue;
        };
        let params = task.actions[action.idx()].params();
        if params.len() != args.len() {
            diags.push(Diagnostic::error(
                codes::PLAN_WRONG_ARITY,
                format!(
                    "the action `{action_name}` takes {} argument{}, but the step gives {}",
                    params.len(),
                    if params.len() == 1 { "" } else { "s" },
                    args.len()
                ),
                name,
            ));
            ok = false;
            continue;
        }
        let mut objs: Vec<ObjectId> = Vec::with_capacity(args.len());
        for (arg, param) in args.iter().zip(params) {
            let obj_name = slice(*arg);
            let Some(o) = task.object_named(&obj_name) else {
                diags.push(Diagnostic::error(
                    codes::PLAN_UNKNOWN_OBJECT,
                    format!("unknown object `{obj_name}`"),
                    *arg,
                ));
                ok = false;
                continue;
            };
            let fits = task.objects[o.idx()].types.iter().any(|t| {
                ancestors
                    .entry(*t)
                    .or_insert_with(|| task.ancestors_of(*t))
                    .iter()
                    .any(|a| param.types.contains(a))
            });
            if !fits {
                diags.push(Diagnostic::error(
                    codes::PLAN_TYPE_MISMATCH,
                    format!(
                        "`{obj_name}` cannot be the parameter `{}` of `{action_name}`: its type does not fit",
                        param.name
                    ),
                    *arg,
                ));
                ok = false;
            }
            objs.push(o);
        }
        if objs.len() == args.len() {
            steps.push(PlanStep { action, args: objs });
        }
    }
    // Lexer and step diagnostics were collected separately; present them in text order.
    let mut diags = diags.into_vec();
    diags.sort_by_key(|d| d.span.start);
    (ok.then_some(steps), diags)
}
