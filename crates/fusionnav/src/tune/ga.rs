//! A generic genetic algorithm over bounded real vectors, with the paper's settings (section 3.2,
//! eq. 23-28) as defaults.
//!
//! # One run of [`minimise`]
//! 1. **Generation 0**: `population` individuals drawn uniformly in `[lower, upper]`, gene by
//!    gene.
//! 2. **Evaluate** every individual of the generation (in parallel, see below): `f_i = F(x_i)`
//!    (eq. 25); a non-finite value counts as `penalty` (eq. 24). The generation's best (eq. 26,
//!    the first one on ties), mean and worst go to [`GenerationStats`] and to `on_generation`.
//! 3. If `generations` populations have been evaluated, stop. Otherwise build the next one:
//!    - **elitism** (off by default, as in the paper): the best individual is copied unchanged into
//!      slot 0 and keeps its fitness (it is not evaluated again);
//!    - **selection**: parents are drawn with replacement by roulette on inverse fitness,
//!      `p_i = (1 / (f_i + eps)) / sum_k 1 / (f_k + eps)` (eq. 27, [`selection_probabilities`]);
//!    - **crossover**: consecutive parents are paired; with probability `crossover_prob` a pair
//!      swaps its tails after a cut drawn uniformly between genes (after gene 1 .. `n - 1`, so with
//!      3 genes after gene 1 or 2; [`one_point_crossover`]); otherwise the children are copies. An
//!      odd last parent is copied;
//!    - **mutation** (random reset, [`MutationScope`]): by default each child, with probability
//!      `mutation_prob`, has one uniformly chosen gene redrawn uniformly in its bounds.
//!
//!    and go to 2.
//!
//! `generations` counts evaluated populations, the initial one included: the paper's 20 x 30 is
//! 600 evaluations (581 with elitism, whose elite is not re-evaluated). The result is the best
//! individual ever evaluated (without elitism the last generation's best may be worse).
//!
//! # Determinism
//! Every random number is drawn from one `ChaCha8Rng` seeded with `seed`, on the calling
//! thread, in a fixed order: the initial population, then per generation the selection draws,
//! the crossover draws, the mutation draws. Only the objective runs in parallel (rayon's
//! `par_iter` over the population, collected in individual order), so for an objective that is a
//! pure function of its genes the result is bit-identical whatever the number of threads.
//! Nothing is cached.
//!
//! ```
//! use fusionnav::tune::ga::{minimise, GaConfig};
//! // The shifted sphere, minimum 0 at (0.3, 0.6, 0.9).
//! let sphere = |x: &[f64]| {
//!     x.iter().zip([0.3, 0.6, 0.9]).map(|(a, b)| (a - b) * (a - b)).sum::<f64>()
//! };
//! let config = GaConfig { population: 30, generations: 40, elitism: true, seed: 7, ..GaConfig::default() };
//! let mut seen = 0;
//! let result = minimise(&config, sphere, |_| seen += 1).unwrap();
//! assert_eq!(seen, 40);
//! assert_eq!(result.history.len(), 40);
//! assert!(result.best_fitness < 0.01, "{result:?}");
//! assert!(result.best.iter().all(|g| (0.0..=1.0).contains(g)));
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How random-reset mutation picks the genes it redraws.
///
/// The paper says "random-reset mutation ... with probability 0.2" without saying per what. The
/// default, [`MutationScope::Individual`], is the common reading of MATLAB-style GA code
/// (`if rand < pm, k = randi(n); x(k) = lb(k) + rand * (ub(k) - lb(k))`): a fifth of the
/// children change one gene. [`MutationScope::Gene`] redraws every gene independently with the
/// probability (with 3 genes, 49% of the children change at least one gene).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MutationScope {
    /// With probability `mutation_prob` per child, one uniformly chosen gene is redrawn.
    #[default]
    Individual,
    /// Each gene of each child is redrawn independently with probability `mutation_prob`.
    Gene,
}

/// Settings of the genetic algorithm; `Default` is the paper's section 3.2.
///
/// In TOML every field is optional and unknown fields are rejected:
///
/// ```
/// use fusionnav::tune::ga::GaConfig;
/// let c: GaConfig = toml::from_str("population = 8\nelitism = true").unwrap();
/// assert_eq!((c.population, c.generations, c.elitism), (8, 30, true));
/// assert!(toml::from_str::<GaConfig>("populaton = 8").is_err());
/// assert!(GaConfig { upper: vec![1.0; 2], ..GaConfig::default() }.validate().is_err());
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaConfig {
    /// Individuals per generation. Default 20 (section 3.2). At least 2.
    pub population: usize,
    /// Populations evaluated, the random initial one included. Default 30 (section 3.2, "maximum
    /// generation number"; the only stopping rule). At least 1.
    pub generations: usize,
    /// Lower bound of each gene. Default `[0, 0, 0]` (section 3.2). Same length as `upper`.
    pub lower: Vec<f64>,
    /// Upper bound of each gene. Default `[1, 1, 1]` (section 3.2). Each `>= lower`.
    pub upper: Vec<f64>,
    /// Probability that a pair of parents is crossed. Default 0.8 (section 3.2).
    pub crossover_prob: f64,
    /// Probability of random-reset mutation (per child or per gene, see `mutation_scope`).
    /// Default 0.2 (section 3.2).
    pub mutation_prob: f64,
    /// What `mutation_prob` applies to. Default [`MutationScope::Individual`] (the paper is
    /// silent).
    pub mutation_scope: MutationScope,
    /// Fitness of a failed evaluation, and of a non-finite objective value. Default `1e6`
    /// (eq. 24).
    pub penalty: f64,
    /// `eps` of eq. 27, keeping `1 / (f + eps)` finite at `f = 0`. Default `1e-9` (the paper only
    /// says "a very small positive constant"). Positive.
    pub epsilon: f64,
    /// Copy the best individual unchanged into the next generation. Default false (the paper
    /// describes no elitism).
    pub elitism: bool,
    /// Seed of the `ChaCha8Rng` that draws every random number. Default 1.
    pub seed: u64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 20,
            generations: 30,
            lower: vec![0.0; 3],
            upper: vec![1.0; 3],
            crossover_prob: 0.8,
            mutation_prob: 0.2,
            mutation_scope: MutationScope::Individual,
            penalty: 1e6,
            epsilon: 1e-9,
            elitism: false,
            seed: 1,
        }
    }
}

/// An invalid [`GaConfig`]: the field, its value and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("GA setting `{field}` = {value}: {reason}")]
pub struct GaError {
    /// The field (`population`, `upper[2]`, ...).
    pub field: String,
    /// The value given.
    pub value: String,
    /// What is wrong.
    pub reason: &'static str,
}

impl GaConfig {
    /// Checks every field; the error names the first one at fault.
    pub fn validate(&self) -> Result<(), GaError> {
        let err = |field: &str, value: String, reason| GaError {
            field: field.to_string(),
            value,
            reason,
        };
        if self.population < 2 {
            return Err(err(
                "population",
                self.population.to_string(),
                "must be at least 2",
            ));
        }
        if self.generations < 1 {
            return Err(err(
                "generations",
                self.generations.to_string(),
                "must be at least 1",
            ));
        }
        if self.lower.is_empty() {
            return Err(err("lower", "[]".into(), "needs at least one gene"));
        }
        if self.lower.len() != self.upper.len() {
            return Err(err(
                "upper",
                format!("{:?}", self.upper),
                "must have as many genes as `lower`",
            ));
        }
        for (i, (&lo, &hi)) in self.lower.iter().zip(&self.upper).enumerate() {
            if !lo.is_finite() {
                return Err(err(
                    &format!("lower[{i}]"),
                    lo.to_string(),
                    "must be finite",
                ));
            }
            if !(hi.is_finite() && hi >= lo) {
                return Err(err(
                    &format!("upper[{i}]"),
                    hi.to_string(),
                    "must be finite and >= the lower bound",
                ));
            }
        }
        for (field, p) in [
            ("crossover_prob", self.crossover_prob),
            ("mutation_prob", self.mutation_prob),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(err(field, p.to_string(), "must be a probability in [0, 1]"));
            }
        }
        if !(self.penalty.is_finite() && self.penalty > 0.0) {
            return Err(err(
                "penalty",
                self.penalty.to_string(),
                "must be positive and finite",
            ));
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return Err(err(
                "epsilon",
                self.epsilon.to_string(),
                "must be positive and finite",
            ));
        }
        Ok(())
    }

    /// Number of genes.
    pub fn genes(&self) -> usize {
        self.lower.len()
    }
}

/// What one generation gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenerationStats {
    /// 0 for the random initial population.
    pub generation: usize,
    /// Smallest fitness of the generation.
    pub best: f64,
    /// Mean fitness of the generation (penalties included).
    pub mean: f64,
    /// Largest fitness of the generation.
    pub worst: f64,
    /// Genes of the generation's best (the first one on ties).
    pub best_genes: Vec<f64>,
    /// Smallest fitness seen so far, this generation included.
    pub best_so_far: f64,
    /// Individuals whose fitness is the penalty or more (failed runs).
    pub failures: usize,
    /// Objective evaluations so far, this generation's included.
    pub evaluations: usize,
}

/// The outcome of [`minimise`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GaResult {
    /// The best genes ever evaluated (eq. 28).
    pub best: Vec<f64>,
    /// Their fitness.
    pub best_fitness: f64,
    /// One entry per generation.
    pub history: Vec<GenerationStats>,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// Selection probabilities of eq. 27: `p_i = (1 / (f_i + eps)) / sum_k 1 / (f_k + eps)`.
///
/// Eq. 27 presumes `f >= 0` (the paper's costs are). When some fitness is negative, every
/// fitness is first shifted by `-min f` so that the smallest is 0; NaN counts as `+inf`, whose
/// probability is 0. The probabilities sum to 1 (up to rounding) and a smaller fitness never
/// gets a smaller probability.
///
/// ```
/// use fusionnav::tune::ga::selection_probabilities;
/// let p = selection_probabilities(&[1.0, 3.0, 1e6], 1e-9);
/// assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
/// assert!((p[0] / p[1] - 3.0).abs() < 1e-6);
/// assert!(p[2] < 1e-5);
/// ```
pub fn selection_probabilities(fitness: &[f64], epsilon: f64) -> Vec<f64> {
    let min = fitness
        .iter()
        .copied()
        .filter(|f| !f.is_nan())
        .fold(f64::INFINITY, f64::min);
    let shift = if min < 0.0 && min.is_finite() {
        -min
    } else {
        0.0
    };
    let inv: Vec<f64> = fitness
        .iter()
        .map(|&f| {
            let g = if f.is_nan() { f64::INFINITY } else { f + shift };
            1.0 / (g + epsilon)
        })
        .collect();
    let total: f64 = inv.iter().sum();
    if total > 0.0 && total.is_finite() {
        inv.iter().map(|w| w / total).collect()
    } else {
        // Every fitness infinite (or a sum overflow): uniform.
        vec![1.0 / fitness.len().max(1) as f64; fitness.len()]
    }
}

/// Roulette-wheel draw: the index `i` whose cumulative probability first exceeds `u` (in
/// `[0, 1)`); the last index with a positive probability if rounding leaves `u` beyond the sum.
///
/// ```
/// use fusionnav::tune::ga::roulette_index;
/// let p = [0.5, 0.0, 0.5];
/// assert_eq!(roulette_index(&p, 0.2), 0);
/// assert_eq!(roulette_index(&p, 0.5), 2);
/// assert_eq!(roulette_index(&p, 0.999_999_999_999), 2);
/// ```
pub fn roulette_index(probabilities: &[f64], u: f64) -> usize {
    let mut cum = 0.0;
    let mut last_positive = 0;
    for (i, &p) in probabilities.iter().enumerate() {
        if p > 0.0 {
            last_positive = i;
        }
        cum += p;
        if u < cum && p > 0.0 {
            return i;
        }
    }
    last_positive
}

/// One-point crossover: the children swap the genes from index `cut` on (`cut` in
/// `1..len`, i.e. the cut lies after gene `cut`, counting from 1). A `cut` of 0 or `len` or more
/// leaves the children copies of the parents.
///
/// ```
/// use fusionnav::tune::ga::one_point_crossover;
/// let (a, b) = one_point_crossover(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0], 1);
/// assert_eq!((a, b), (vec![1.0, 5.0, 6.0], vec![4.0, 2.0, 3.0]));
/// ```
pub fn one_point_crossover(a: &[f64], b: &[f64], cut: usize) -> (Vec<f64>, Vec<f64>) {
    let mut c = a.to_vec();
    let mut d = b.to_vec();
    let n = a.len().min(b.len());
    if cut > 0 && cut < n {
        c[cut..n].copy_from_slice(&b[cut..n]);
        d[cut..n].copy_from_slice(&a[cut..n]);
    }
    (c, d)
}

/// Random-reset mutation of `genes` in place, as [`GaConfig::mutation_scope`] says: redrawn
/// genes are uniform in `[lower[k], upper[k]]`. Returns how many genes were redrawn. The draws
/// are, in this order: for [`MutationScope::Individual`] one `f64` (mutate?) and, when it
/// mutates, one index and one value; for [`MutationScope::Gene`], per gene one `f64` and, when
/// it mutates, one value.
///
/// ```
/// use fusionnav::tune::ga::{mutate, MutationScope};
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let mut x = vec![5.0, 5.0, 5.0]; // outside the bounds on purpose
/// let n = mutate(&mut x, &[0.0; 3], &[1.0; 3], 1.0, MutationScope::Gene, &mut rng);
/// assert_eq!(n, 3);
/// assert!(x.iter().all(|g| (0.0..=1.0).contains(g)));
/// ```
pub fn mutate(
    genes: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    probability: f64,
    scope: MutationScope,
    rng: &mut ChaCha8Rng,
) -> usize {
    let n = genes.len().min(lower.len()).min(upper.len());
    if n == 0 {
        return 0;
    }
    match scope {
        MutationScope::Individual => {
            if rng.random::<f64>() < probability {
                let k = rng.random_range(0..n);
                genes[k] = uniform(lower[k], upper[k], rng);
                1
            } else {
                0
            }
        }
        MutationScope::Gene => {
            let mut count = 0;
            for k in 0..n {
                if rng.random::<f64>() < probability {
                    genes[k] = uniform(lower[k], upper[k], rng);
                    count += 1;
                }
            }
            count
        }
    }
}

/// Uniform in `[lo, hi]` (exactly `lo` when the interval is empty).
fn uniform(lo: f64, hi: f64, rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random();
    (lo + u * (hi - lo)).clamp(lo, hi)
}

/// Minimises `objective` over the box `[lower, upper]` (see the [module docs](self) for the
/// algorithm). `on_generation` is called after each generation's evaluation, on the calling
/// thread (for progress bars and CSV rows). The only error is an invalid `config`.
pub fn minimise<F, G>(
    config: &GaConfig,
    objective: F,
    mut on_generation: G,
) -> Result<GaResult, GaError>
where
    F: Fn(&[f64]) -> f64 + Sync,
    G: FnMut(&GenerationStats),
{
    config.validate()?;
    let n = config.population;
    let dim = config.genes();
    let (lower, upper) = (&config.lower[..], &config.upper[..]);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let penalty = config.penalty;
    let sanitise = |v: f64| if v.is_finite() { v } else { penalty };

    let mut population: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            (0..dim)
                .map(|k| uniform(lower[k], upper[k], &mut rng))
                .collect()
        })
        .collect();
    // Fitness of individuals already known (the elite); `None` = to evaluate.
    let mut known: Vec<Option<f64>> = vec![None; n];
    let mut history = Vec::with_capacity(config.generations);
    let mut evaluations = 0usize;
    let mut best: Vec<f64> = population[0].clone();
    let mut best_fitness = f64::INFINITY;

    for generation in 0..config.generations {
        // Evaluate (in parallel, collected in individual order).
        let fitness: Vec<f64> = population
            .par_iter()
            .zip(known.par_iter())
            .map(|(x, k)| match k {
                Some(f) => *f,
                None => sanitise(objective(x)),
            })
            .collect();
        evaluations += known.iter().filter(|k| k.is_none()).count();

        let mut gen_best = 0;
        for (i, &f) in fitness.iter().enumerate() {
            if f < fitness[gen_best] {
                gen_best = i;
            }
        }
        if fitness[gen_best] < best_fitness {
            best_fitness = fitness[gen_best];
            best = population[gen_best].clone();
        }
        let stats = GenerationStats {
            generation,
            best: fitness[gen_best],
            mean: fitness.iter().sum::<f64>() / n as f64,
            worst: fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            best_genes: population[gen_best].clone(),
            best_so_far: best_fitness,
            failures: fitness.iter().filter(|&&f| f >= penalty).count(),
            evaluations,
        };
        on_generation(&stats);
        history.push(stats);
        if generation + 1 == config.generations {
            break;
        }

        // Next generation.
        let mut next: Vec<Vec<f64>> = Vec::with_capacity(n);
        known = vec![None; n];
        if config.elitism {
            next.push(population[gen_best].clone());
            known[0] = Some(fitness[gen_best]);
        }
        let children = n - next.len();
        let p = selection_probabilities(&fitness, config.epsilon);
        let parents: Vec<usize> = (0..children)
            .map(|_| roulette_index(&p, rng.random::<f64>()))
            .collect();
        for pair in parents.chunks(2) {
            match *pair {
                [a, b] => {
                    let crossed = rng.random::<f64>() < config.crossover_prob;
                    let (c, d) = if crossed && dim > 1 {
                        let cut = rng.random_range(1..dim);
                        one_point_crossover(&population[a], &population[b], cut)
                    } else {
                        (population[a].clone(), population[b].clone())
                    };
                    next.push(c);
                    next.push(d);
                }
                [a] => next.push(population[a].clone()),
                _ => {}
            }
        }
        let first_child = n - children;
        for child in &mut next[first_child..] {
            mutate(
                child,
                lower,
                upper,
                config.mutation_prob,
                config.mutation_scope,
                &mut rng,
            );
        }
        population = next;
    }
    Ok(GaResult {
        best,
        best_fitness,
        history,
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: &[f64]) -> f64 {
        x.iter()
            .zip([0.3, 0.6, 0.9])
            .map(|(a, b)| (a - b) * (a - b))
            .sum()
    }

    #[test]
    fn defaults_are_the_papers() {
        let c = GaConfig::default();
        assert_eq!((c.population, c.generations), (20, 30));
        assert_eq!(
            (c.lower.clone(), c.upper.clone()),
            (vec![0.0; 3], vec![1.0; 3])
        );
        assert_eq!(
            (c.crossover_prob, c.mutation_prob, c.penalty),
            (0.8, 0.2, 1e6)
        );
        assert!(!c.elitism);
        assert!(c.validate().is_ok());
    }

    #[test]
    fn evaluation_count_matches_the_papers_budget() {
        let r = minimise(&GaConfig::default(), sphere, |_| {}).unwrap();
        assert_eq!(r.evaluations, 600);
        let c = GaConfig {
            elitism: true,
            ..GaConfig::default()
        };
        let r = minimise(&c, sphere, |_| {}).unwrap();
        assert_eq!(r.evaluations, 20 + 29 * 19);
        // With elitism the generation's best never gets worse.
        for w in r.history.windows(2) {
            assert!(w[1].best <= w[0].best);
        }
    }

    #[test]
    fn non_finite_values_are_the_penalty() {
        let c = GaConfig {
            population: 4,
            generations: 2,
            ..GaConfig::default()
        };
        let r = minimise(&c, |_| f64::NAN, |_| {}).unwrap();
        assert_eq!(r.best_fitness, 1e6);
        assert!(r.history.iter().all(|g| g.failures == 4 && g.worst == 1e6));
    }

    #[test]
    fn negative_fitness_is_shifted_and_nan_gets_nothing() {
        let p = selection_probabilities(&[-2.0, -1.0, f64::NAN], 1e-9);
        assert!(p[0] > p[1] && p[2] == 0.0);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let p = selection_probabilities(&[f64::INFINITY; 4], 1e-9);
        assert_eq!(p, vec![0.25; 4]);
    }

    #[test]
    fn invalid_settings_are_named() {
        let bad = GaConfig {
            crossover_prob: 1.5,
            ..GaConfig::default()
        };
        let e = minimise(&bad, sphere, |_| {}).unwrap_err();
        assert_eq!(e.field, "crossover_prob");
        let bad = GaConfig {
            lower: vec![0.0, 2.0, 0.0],
            ..GaConfig::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "upper[1]");
    }

    #[test]
    fn one_gene_never_crosses() {
        let c = GaConfig {
            lower: vec![-1.0],
            upper: vec![1.0],
            elitism: true,
            ..GaConfig::default()
        };
        let r = minimise(&c, |x| x[0] * x[0], |_| {}).unwrap();
        assert!(r.best[0].abs() < 0.1, "{:?}", r.best);
    }
}
