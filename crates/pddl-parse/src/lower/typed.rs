//! Typed lists, types, skeletons and function declarations.
use super::{describe, describe_opt, merge_trivia, Lowerer};
use crate::ast::{FunctionDecl, FunctionType, Name, Skeleton, Type, TypedName};
use crate::diagnostic::{Code, Diagnostic};
use crate::sexpr::{AtomKind, Sexpr};
use crate::span::Span;

/// What the entries of a typed list must be.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Entries {
    /// Object, constant or type names.
    Names,
    /// `?variables` (parameters, quantifiers).
    Variables,
}

const TYPE_HELP: &str = "a type is a name or `(either TYPE1 TYPE2 ...)`, as in `?x ?y - location`";

impl Lowerer<'_> {
    /// BNF `<typed list (x)>`: `a b - t c - (either u v) d`, flattened to
    /// one entry per name. The last name of each group also takes the
    /// comments on its `- type`.
    pub(crate) fn typed_list<'a>(
        &mut self,
        items: impl Iterator<Item = Sexpr<'a>>,
        entries: Entries,
        help: &str,
    ) -> Option<Vec<TypedName>> {
        let mut res: Vec<TypedName> = Vec::new();
        let mut group_start = 0;
        // Entries rejected since the last `- type`: they still make the
        // group non-empty, so a bad name does not also cause a complaint
        // about a `-` with nothing before it.
        let mut n_rejected = 0;
        let mut last_name: Option<Sexpr<'a>> = None;
        let mut ok = true;
        let mut items = items.peekable();
        while let Some(item) = items.next() {
            if let Some((ty, type_node)) = self.type_after_dash(item, &mut items) {
                let Some(ty) = ty else {
                    ok = false;
                    continue;
                };
                if res.len() == group_start && n_rejected == 0 {
                    self.diag(
                        Diagnostic::error(
                            Code::ExpectedName,
                            item.span(),
                            format!("expected {} before `- type`, found `-`", entries.noun()),
                        )
                        .with_help(help),
                    );
                    ok = false;
                    continue;
                }
                for entry in &mut res[group_start..] {
                    entry.ty = Some(ty.clone());
                }
                n_rejected = 0;
                if let (Some(last), Some(type_node)) = (last_name, type_node) {
                    let extra =
                        self.trivia_for(last.idx() + 1, type_node.subtree_end(), last.start());
                    if let Some(entry) = res.last_mut() {
                        merge_trivia(&mut entry.trivia, extra);
                    }
                }
                group_start = res.len();
                continue;
            }
            let fits = match entries {
                Entries::Names => item.atom_kind() == Some(AtomKind::Name),
                Entries::Variables => item.atom_kind() == Some(AtomKind::Variable),
            };
            if !fits {
                self.diag(
                    Diagnostic::error(
                        if entries == Entries::Variables {
                            Code::ExpectedVariable
                        } else {
                            Code::ExpectedName
                        },
                        item.span(),
                        format!(
                            "expected {} or `- type`, found {}",
                            entries.noun(),
                            describe(item)
                        ),
                    )
                    .with_help(help),
                );
                ok = false;
                n_rejected += 1;
                continue;
            }
            let trivia = self.trivia(item);
            res.push(TypedName {
                name: self.to_name(item),
                ty: None,
                trivia,
            });
            last_name = Some(item);
        }
        ok.then_some(res)
    }

    /// When `item` is `-` (or `-type` written without the space), the type
    /// it gives and the node that spelled the type; `None` for any other
    /// item. The type is `None` after an error.
    fn type_after_dash<'a>(
        &mut self,
        item: Sexpr<'a>,
        items: &mut impl Iterator<Item = Sexpr<'a>>,
    ) -> Option<(Option<Type>, Option<Sexpr<'a>>)> {
        if item.atom_kind() != Some(AtomKind::Name) || !item.text().starts_with('-') {
            return None;
        }
        if item.text() == "-" {
            let type_node = items.next();
            return Some((self.ty(type_node, item), type_node));
        }
        Some((Some(self.dashed_type(item)), Some(item)))
    }

    /// `depot market -place` (IPC-5 TPP and others): every other planner
    /// reads `-place` as `- place`. PDDL names start with a letter, so a
    /// name starting with `-` in a typed list is always this slip.
    fn dashed_type(&mut self, item: Sexpr<'_>) -> Type {
        let meant = &item.text()[1..];
        self.diag(
            Diagnostic::warning(
                Code::DashedTypeName,
                item.span(),
                format!(
                    "`{}` has no space after `-`, read as `- {meant}`",
                    item.text()
                ),
            )
            .with_label(format!("read as `- {meant}`"))
            .with_help(format!("write `- {meant}`, with a space, to give a type")),
        );
        let span = item.span();
        Type::Name(Name {
            text: meant.to_owned(),
            span: Span {
                start: span.start + 1,
                ..span
            },
        })
    }

    /// BNF `<type>` after a `-`.
    pub(crate) fn ty(&mut self, node: Option<Sexpr<'_>>, dash: Sexpr<'_>) -> Option<Type> {
        let Some(node) = node else {
            return self.fail(
                Code::ExpectedType,
                dash.span(),
                "expected a type after `-`, found `)`".to_owned(),
                TYPE_HELP,
            );
        };
        if node.atom_kind() == Some(AtomKind::Name) {
            return Some(Type::Name(self.to_name(node)));
        }
        if node.is_list() && node.head().is_some_and(|it| it.is_word("either")) {
            let mut names = Vec::new();
            for member in node.children().skip(1) {
                if member.atom_kind() != Some(AtomKind::Name) {
                    return self.fail(
                        Code::ExpectedType,
                        member.span(),
                        format!(
                            "expected a type name inside `either`, found {}",
                            describe(member)
                        ),
                        TYPE_HELP,
                    );
                }
                names.push(self.to_name(member));
            }
            if names.is_empty() {
                return self.fail(
                    Code::ExpectedType,
                    node.span(),
                    "expected at least one type in `(either ...)`, found `)`".to_owned(),
                    TYPE_HELP,
                );
            }
            return Some(Type::Either(names, node.span()));
        }
        self.fail(
            Code::ExpectedType,
            node.span(),
            format!("expected a type after `-`, found {}", describe(node)),
            TYPE_HELP,
        )
    }

    /// BNF `<atomic formula skeleton>`: `(name ?x - t ...)`.
    pub(crate) fn skeleton(&mut self, node: Sexpr<'_>, what: &str, help: &str) -> Option<Skeleton> {
        if !node.is_list() {
            return self.fail(
                Code::ExpectedSkeleton,
                node.span(),
                format!(
                    "expected a {what} declaration `(NAME ?x - type ...)`, found {}",
                    describe(node)
                ),
                help,
            );
        }
        let mut children = node.children();
        let head = children.next();
        if head.and_then(Sexpr::atom_kind) != Some(AtomKind::Name) {
            return self.fail(
                Code::ExpectedSkeleton,
                head.map_or(node.span(), Sexpr::span),
                format!("expected the {what} name, found {}", describe_opt(head)),
                help,
            );
        }
        let name = head.map(|it| self.to_name(it))?;
        let params = self.typed_list(children, Entries::Variables, help)?;
        let trivia = self.trivia(node);
        Some(Skeleton {
            name,
            params,
            span: node.span(),
            trivia,
        })
    }

    /// BNF `<function typed list>`: skeletons, each group optionally
    /// followed by `- number` or `- type`.
    pub(crate) fn function_decls<'a>(
        &mut self,
        items: impl Iterator<Item = Sexpr<'a>>,
        help: &str,
    ) -> Vec<FunctionDecl> {
        let mut res: Vec<FunctionDecl> = Vec::new();
        let mut group_start = 0;
        let mut last_item: Option<Sexpr<'a>> = None;
        let mut items = items.peekable();
        while let Some(item) = items.next() {
            if let Some((ty, type_node)) = self.type_after_dash(item, &mut items) {
                let Some(ty) = ty else {
                    continue;
                };
                let ty = match ty {
                    Type::Name(name) if name.is("number") => FunctionType::Number(name.span),
                    other => FunctionType::Object(other),
                };
                if res.len() == group_start {
                    self.diag(
                        Diagnostic::error(
                            Code::ExpectedSkeleton,
                            item.span(),
                            "expected a function declaration `(NAME ?x - type ...)` before `- type`, found `-`",
                        )
                        .with_help(help),
                    );
                    continue;
                }
                for decl in &mut res[group_start..] {
                    decl.ty = ty.clone();
                }
                if let (Some(last), Some(type_node)) = (last_item, type_node) {
                    let extra =
                        self.trivia_for(last.subtree_end(), type_node.subtree_end(), last.start());
                    if let Some(decl) = res.last_mut() {
                        merge_trivia(&mut decl.skeleton.trivia, extra);
                    }
                }
                group_start = res.len();
                continue;
            }
            if let Some(skeleton) = self.skeleton(item, "function", help) {
                res.push(FunctionDecl {
                    skeleton,
                    ty: FunctionType::Implicit,
                });
                last_item = Some(item);
            } else {
                self.release(item);
            }
        }
        res
    }
}

impl Entries {
    fn noun(self) -> &'static str {
        match self {
            Entries::Names => "a name",
            Entries::Variables => "a `?variable`",
        }
    }
}
