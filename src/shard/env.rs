//! Which shard a scheduler's task renders, from the variables the scheduler sets: a Slurm job
//! array's `SLURM_ARRAY_TASK_ID` (with `SLURM_ARRAY_TASK_MIN`, `_STEP` and `_COUNT`), or a
//! Kubernetes Indexed Job's `JOB_COMPLETION_INDEX` (whose count the Job does not publish, so the
//! caller gives it). Variables are read through a lookup function, so tests need no process
//! environment.

use super::ShardError;

/// Task `index` of `count` (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardIndex {
    pub index: u32,
    pub count: u32,
}

impl ShardIndex {
    /// `I/N` as written on the command line (`--shard 3/16`).
    pub fn parse(text: &str) -> Result<ShardIndex, ShardError> {
        let bad = || ShardError::Syntax {
            what: "shard",
            text: text.to_string(),
            expected: "I/N: shard I (from 0) of N".to_string(),
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index = i.trim().parse().map_err(|_| bad())?;
        let count = n.trim().parse().map_err(|_| bad())?;
        ShardIndex::new(index, count)
    }

    /// Task `index` of `count`, checked.
    pub fn new(index: u32, count: u32) -> Result<ShardIndex, ShardError> {
        if count == 0 || index >= count {
            return Err(ShardError::Index { index, count });
        }
        Ok(ShardIndex { index, count })
    }
}

/// The shard of this task from the scheduler's variables (`var` looks one up); `count` is the
/// number of tasks when the scheduler does not say (`--shard-count`), and must agree when it does.
pub fn from_env(
    var: &dyn Fn(&str) -> Option<String>,
    count: Option<u32>,
) -> Result<ShardIndex, ShardError> {
    let number = |name: &'static str| -> Result<Option<u32>, ShardError> {
        match var(name) {
            None => Ok(None),
            Some(text) => text
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| ShardError::Variable { name, text }),
        }
    };
    if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
        let tasks = number("SLURM_ARRAY_TASK_COUNT")?.ok_or(ShardError::NoArrayCount)?;
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        if let Some(max) = number("SLURM_ARRAY_TASK_MAX")? {
            // A list of ids such as 0,3,7 has no step that numbers its tasks 0, 1, 2.
            if max < min || (max - min) / step + 1 != tasks || (max - min) % step != 0 {
                return Err(ShardError::Sparse {
                    min,
                    max,
                    step,
                    count: tasks,
                });
            }
        }
        if id < min || (id - min) % step != 0 {
            return Err(ShardError::NotInArray { id, min, step });
        }
        if let Some(given) = count.filter(|&c| c != tasks) {
            return Err(ShardError::CountDisagrees {
                given,
                name: "SLURM_ARRAY_TASK_COUNT",
                found: tasks,
            });
        }
        return ShardIndex::new((id - min) / step, tasks);
    }
    if let Some(index) = number("JOB_COMPLETION_INDEX")? {
        let count = count.ok_or(ShardError::NoJobCount)?;
        return ShardIndex::new(index, count);
    }
    Err(ShardError::NoScheduler)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn a_slurm_array_numbers_its_tasks_from_its_first_id_by_its_step() {
        let vars = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "15"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ];
        assert_eq!(
            from_env(&env(&vars), None).unwrap(),
            ShardIndex { index: 3, count: 8 }
        );
        let plain = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(
            from_env(&env(&plain), Some(4)).unwrap(),
            ShardIndex { index: 3, count: 4 }
        );
        assert_eq!(
            from_env(&env(&plain), Some(5)).unwrap_err().to_string(),
            "shard: --shard-count 5 disagrees with SLURM_ARRAY_TASK_COUNT=4"
        );
    }

    #[test]
    fn a_sparse_array_or_a_missing_count_is_an_error_naming_the_variable() {
        let sparse = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        let err = from_env(&env(&sparse), None).unwrap_err().to_string();
        assert!(
            err.contains("0 to 7 by 1 are not 3 evenly spaced tasks"),
            "{err}"
        );
        let no_count = [("SLURM_ARRAY_TASK_ID", "3")];
        assert_eq!(
            from_env(&env(&no_count), None).unwrap_err().to_string(),
            "shard: SLURM_ARRAY_TASK_ID is set, but not SLURM_ARRAY_TASK_COUNT"
        );
        let bad = [("SLURM_ARRAY_TASK_ID", "x1")];
        assert_eq!(
            from_env(&env(&bad), None).unwrap_err().to_string(),
            "shard: SLURM_ARRAY_TASK_ID=x1 is not a whole number"
        );
    }

    #[test]
    fn a_kubernetes_index_needs_the_count_from_the_command_line() {
        let k8s = [("JOB_COMPLETION_INDEX", "5")];
        assert_eq!(
            from_env(&env(&k8s), Some(6)).unwrap(),
            ShardIndex { index: 5, count: 6 }
        );
        let err = from_env(&env(&k8s), None).unwrap_err().to_string();
        assert!(
            err.contains("pass --shard-count N, the Job's .spec.completions"),
            "{err}"
        );
        assert_eq!(
            from_env(&env(&k8s), Some(5)).unwrap_err().to_string(),
            "shard: shard 5 of 5 does not exist: shards are numbered 0 to 4"
        );
        let err = from_env(&env(&[]), None).unwrap_err().to_string();
        assert!(err.contains("neither SLURM_ARRAY_TASK_ID"), "{err}");
    }

    #[test]
    fn an_explicit_shard_parses_as_index_slash_count() {
        assert_eq!(
            ShardIndex::parse("3/16").unwrap(),
            ShardIndex {
                index: 3,
                count: 16
            }
        );
        assert!(ShardIndex::parse("16/16").is_err() && ShardIndex::parse("3").is_err());
    }
}
