//! Pruning a kernel's naga module: each `if` whose condition the variant's flags decide is
//! replaced by the arm it takes, the statements after an arm that always leaves are dropped,
//! and the result of a call that no longer happens stands for nothing. What is known is what
//! does not depend on the invocation: the module's constants, the loads of a local variable
//! that holds a known value where it is loaded (WGSL's `&&` and `||` are lowered to such a
//! variable), and the result of a function that always returns one known value.

use std::collections::{HashMap, HashSet};

use naga::{
    BinaryOperator, Block, Expression, Handle, Literal, LocalVariable, Statement, UnaryOperator,
};

/// Removes, in every function, each `if` whose condition is known and the statements after a
/// branch that always leaves its block.
pub fn prune(module: &mut naga::Module) {
    let returns: Vec<_> = module
        .functions
        .iter()
        .map(|(_, f)| f.result.as_ref().map(|r| r.ty))
        .collect();
    // Callees come before their callers in the arena, so a call's known result is known by
    // the time its caller is pruned.
    let mut results = HashMap::new();
    let functions = module.functions.iter_mut().map(|(h, f)| (Some(h), f));
    let entries = module
        .entry_points
        .iter_mut()
        .map(|e| (None, &mut e.function));
    for (handle, function) in functions.chain(entries) {
        let mut pruner = Pruner {
            constants: &module.constants,
            globals: &module.global_expressions,
            results: &results,
            exprs: &function.expressions,
            loads: HashMap::new(),
        };
        // naga gives a variable its initial value at the function's start only where that
        // value is constant and the declaration is in no loop; elsewhere it is a store.
        let mut vars: Vars = function
            .local_variables
            .iter()
            .filter_map(|(v, var)| Some((v, pruner.value(var.init?)?)))
            .collect();
        let body = std::mem::take(&mut function.body);
        let body = pruner.block(body, &mut vars);
        let result = pruner.constant_result(&body);
        function.body = body;
        if let (Some(handle), Some(result)) = (handle, result) {
            results.insert(handle, result);
        }
        orphans_to_zero(function, &returns);
    }
}

/// Gives the result of each call that `prune` removed a value of its own (zero), so that the
/// expression stands for no call: the compaction then drops it, and the function if no call
/// is left.
fn orphans_to_zero(function: &mut naga::Function, returns: &[Option<Handle<naga::Type>>]) {
    let mut called = HashSet::new();
    calls(&function.body, &mut called);
    for (handle, expr) in function.expressions.iter_mut() {
        if let Expression::CallResult(callee) = *expr {
            if !called.contains(&handle) {
                let ty = returns[callee.index()].expect("a call's result has a type");
                *expr = Expression::ZeroValue(ty);
            }
        }
    }
}

/// The result expressions of the calls in `block`.
fn calls(block: &Block, out: &mut HashSet<Handle<Expression>>) {
    each_statement(block, &mut |statement| {
        if let Statement::Call {
            result: Some(r), ..
        } = *statement
        {
            out.insert(r);
        }
    });
}

/// Calls `f` on every statement of `block`, those of its nested blocks too, outer first.
pub fn each_statement(block: &Block, f: &mut impl FnMut(&Statement)) {
    for statement in block.iter() {
        f(statement);
        match statement {
            Statement::Block(b) => each_statement(b, f),
            Statement::If { accept, reject, .. } => {
                each_statement(accept, f);
                each_statement(reject, f);
            }
            Statement::Loop {
                body, continuing, ..
            } => {
                each_statement(body, f);
                each_statement(continuing, f);
            }
            Statement::Switch { cases, .. } => {
                cases.iter().for_each(|c| each_statement(&c.body, f))
            }
            _ => {}
        }
    }
}

/// The boolean local variables whose value is known at a point of a block.
type Vars = HashMap<Handle<LocalVariable>, bool>;

/// What is known of one function's booleans as its body is pruned, in order: the module's
/// constants (the overrides' values), and the loads of local variables that hold a known value
/// where they are loaded (WGSL's `&&` and `||` are lowered to such a variable).
struct Pruner<'a> {
    constants: &'a naga::Arena<naga::Constant>,
    globals: &'a naga::Arena<Expression>,
    results: &'a HashMap<Handle<naga::Function>, bool>,
    exprs: &'a naga::Arena<Expression>,
    loads: HashMap<Handle<Expression>, bool>,
}

impl Pruner<'_> {
    /// The value of the function's boolean `expr`, where it does not depend on the invocation.
    fn value(&self, expr: Handle<Expression>) -> Option<bool> {
        self.value_in(expr, self.exprs)
    }

    fn value_in(&self, expr: Handle<Expression>, exprs: &naga::Arena<Expression>) -> Option<bool> {
        let local = std::ptr::eq(exprs, self.exprs);
        match exprs[expr] {
            Expression::Literal(Literal::Bool(b)) => Some(b),
            Expression::Constant(c) => self.value_in(self.constants[c].init, self.globals),
            Expression::Load { .. } if local => self.loads.get(&expr).copied(),
            Expression::CallResult(f) if local => self.results.get(&f).copied(),
            Expression::Unary {
                op: UnaryOperator::LogicalNot,
                expr,
            } => self.value_in(expr, exprs).map(|b| !b),
            Expression::Binary { op, left, right } => {
                let (l, r) = (self.value_in(left, exprs), self.value_in(right, exprs));
                match op {
                    BinaryOperator::LogicalAnd => match (l, r) {
                        (Some(false), _) | (_, Some(false)) => Some(false),
                        (Some(true), Some(true)) => Some(true),
                        _ => None,
                    },
                    BinaryOperator::LogicalOr => match (l, r) {
                        (Some(true), _) | (_, Some(true)) => Some(true),
                        (Some(false), Some(false)) => Some(false),
                        _ => None,
                    },
                    _ => None,
                }
            }
            _ => None,
        }
    }

    /// The value a pruned function body always returns, where it does nothing else but name
    /// values and set its own variables: a call of it then has a known result.
    fn constant_result(&self, body: &Block) -> Option<bool> {
        let mut result = None;
        for statement in body.iter() {
            match *statement {
                Statement::Emit(_) => {}
                Statement::Store { pointer, .. } if self.root(pointer).is_some() => {}
                Statement::Return { value: Some(v) } => result = self.value(v),
                _ => return None,
            }
        }
        result
    }

    /// `block` with its known branches taken and its unreachable statements dropped; `vars`
    /// is what is known on entry, and on exit what is known after it.
    fn block(&mut self, block: Block, vars: &mut Vars) -> Block {
        let mut out = Block::with_capacity(block.len());
        self.append(block, vars, &mut out);
        out
    }

    /// Appends `block`, pruned, to `out`; false where it always leaves (the rest of the
    /// enclosing block is then unreachable).
    fn append(&mut self, block: Block, vars: &mut Vars, out: &mut Block) -> bool {
        for (statement, span) in block.span_into_iter() {
            let statement = match statement {
                Statement::If {
                    condition,
                    accept,
                    reject,
                } => match self.value(condition) {
                    Some(taken) => {
                        if !self.append(if taken { accept } else { reject }, vars, out) {
                            return false;
                        }
                        continue;
                    }
                    None => {
                        let arms = self.arms(vec![accept, reject], vars);
                        let [accept, reject] = arms.try_into().expect("two arms");
                        Statement::If {
                            condition,
                            accept,
                            reject,
                        }
                    }
                },
                Statement::Loop {
                    body,
                    continuing,
                    break_if,
                } => {
                    // What the loop may store is unknown everywhere in it, and `continuing` is
                    // also reached from each `continue`: both start from the state on entry.
                    let stored = self.stored(&[&body, &continuing]);
                    vars.retain(|v, _| !stored.contains(v));
                    Statement::Loop {
                        body: self.block(body, &mut vars.clone()),
                        continuing: self.block(continuing, &mut vars.clone()),
                        break_if,
                    }
                }
                Statement::Switch { selector, cases } => {
                    let (heads, bodies): (Vec<_>, Vec<_>) = cases
                        .into_iter()
                        .map(|c| ((c.value, c.fall_through), c.body))
                        .unzip();
                    let bodies = self.arms(bodies, vars);
                    let cases = heads.into_iter().zip(bodies);
                    let cases = cases
                        .map(|((value, fall_through), body)| naga::SwitchCase {
                            value,
                            body,
                            fall_through,
                        })
                        .collect();
                    Statement::Switch { selector, cases }
                }
                Statement::Block(inner) => Statement::Block(self.block(inner, vars)),
                other => {
                    self.track(&other, vars);
                    other
                }
            };
            let left = leaves(&statement);
            out.push(statement, span);
            if left {
                return false;
            }
        }
        true
    }

    /// The arms of a branch whose arm is not known, each pruned from what is known before
    /// it, less what any arm may store (a switch's case may fall through into the next); after
    /// them, that is still not known.
    fn arms(&mut self, arms: Vec<Block>, vars: &mut Vars) -> Vec<Block> {
        let stored = self.stored(&arms.iter().collect::<Vec<_>>());
        vars.retain(|v, _| !stored.contains(v));
        let pruned = arms
            .into_iter()
            .map(|arm| self.block(arm, &mut vars.clone()));
        pruned.collect()
    }

    /// Follows a straight-line statement: the loads it emits of variables with known values,
    /// the value it stores, the variables a call may write through a pointer.
    fn track(&mut self, statement: &Statement, vars: &mut Vars) {
        match *statement {
            Statement::Emit(ref range) => {
                for h in range.clone() {
                    if let Expression::Load { pointer } = self.exprs[h] {
                        if let Expression::LocalVariable(v) = self.exprs[pointer] {
                            if let Some(&b) = vars.get(&v) {
                                self.loads.insert(h, b);
                            }
                        }
                    }
                }
            }
            Statement::Store { pointer, value } => {
                if let Some(v) = self.root(pointer) {
                    let whole = matches!(self.exprs[pointer], Expression::LocalVariable(_));
                    match self.value(value).filter(|_| whole) {
                        Some(b) => vars.insert(v, b),
                        None => vars.remove(&v),
                    };
                }
            }
            _ => {
                let mut stored = HashSet::new();
                self.writes(statement, &mut stored);
                vars.retain(|v, _| !stored.contains(v));
            }
        }
    }

    /// The local variable at the root of `pointer`'s access chain, if any.
    fn root(&self, pointer: Handle<Expression>) -> Option<Handle<LocalVariable>> {
        match self.exprs[pointer] {
            Expression::LocalVariable(v) => Some(v),
            Expression::Access { base, .. } | Expression::AccessIndex { base, .. } => {
                self.root(base)
            }
            _ => None,
        }
    }

    /// The local variables that any statement of `blocks` may write.
    fn stored(&self, blocks: &[&Block]) -> HashSet<Handle<LocalVariable>> {
        let mut stored = HashSet::new();
        for block in blocks {
            each_statement(block, &mut |s| self.writes(s, &mut stored));
        }
        stored
    }

    /// Adds the local variables that `statement` itself may write to `stored`: those it
    /// stores, those it hands a call or an atomic by pointer.
    fn writes(&self, statement: &Statement, stored: &mut HashSet<Handle<LocalVariable>>) {
        match *statement {
            Statement::Store { pointer, .. } | Statement::Atomic { pointer, .. } => {
                stored.extend(self.root(pointer));
            }
            Statement::Call { ref arguments, .. } => {
                stored.extend(arguments.iter().filter_map(|&a| self.root(a)));
            }
            _ => {}
        }
    }
}

/// Whether `statement` always leaves its block.
fn leaves(statement: &Statement) -> bool {
    matches!(
        statement,
        Statement::Break | Statement::Continue | Statement::Return { .. } | Statement::Kill
    )
}
