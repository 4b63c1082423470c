//! One kinematic state's graph: goal spaces, their member configurations,
//! local-planner edges, the job queue, and the time-monotone search for a
//! solution (thesis 6.7.1–6.7.3).

use super::*;

impl Graph {
    pub(super) fn new(state: KinematicStateIndex, seed: u64, problem: &Problem) -> Self {
        let mut g = Graph {
            state,
            rng: ChaCha8Rng::seed_from_u64(
                seed ^ (state.0 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            ),
            spaces: vec![
                Space {
                    goal: GoalSpace::configuration(&problem.start),
                    kind: Kind::Start,
                    members: vec![],
                },
                Space {
                    goal: problem.goal,
                    kind: Kind::Goal,
                    members: vec![],
                },
            ],
            nodes: vec![],
            edges: vec![],
            adj: vec![],
            parent: vec![],
            jobs: VecDeque::new(),
            tried: BTreeSet::new(),
            run_best: vec![],
            intermediate: 0,
            dead_ends: vec![],
            meetings: vec![],
            turns: 0,
        };
        g.add_node(problem.start, START);
        if problem.goal.is_configuration(&problem.space) {
            let q = problem.goal.project(&problem.space, &problem.start);
            g.add_node(q, GOAL);
        }
        g.jobs.push_back(Job::Reach {
            from: START,
            to: GOAL,
        });
        g.jobs.push_back(Job::Reach {
            from: GOAL,
            to: START,
        });
        g
    }

    pub(super) fn add_node(&mut self, q: Config, space: usize) -> usize {
        let id = self.nodes.len();
        self.nodes.push(Node { q, space });
        self.adj.push(vec![]);
        self.parent.push(id);
        self.run_best.push(f64::INFINITY);
        self.spaces[space].members.push(id);
        id
    }

    pub(super) fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    pub(super) fn add_edge(
        &mut self,
        a: usize,
        b: usize,
        configs: Vec<Config>,
        space: &StateSpace,
    ) {
        let length = configs
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum();
        let id = self.edges.len();
        self.edges.push(Edge {
            a,
            b,
            configs,
            length,
        });
        self.adj[a].push(id);
        self.adj[b].push(id);
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo;
        }
    }

    /// Per node: whether a time-monotone path of the graph leads from it to
    /// a member of goal space `to`, running forward (time never falls along
    /// it) or backward (time never rises).
    pub(super) fn reaching(&self, to: usize, direction: TimeDirection) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = self.spaces[to].members.clone();
        for &m in &stack {
            seen[m] = true;
        }
        // Backwards from the members: `u` precedes `v` on such a path when
        // the step from `u` to `v` goes the run's way in time.
        while let Some(v) = stack.pop() {
            let tv = self.nodes[v].q.t;
            for &e in &self.adj[v] {
                let edge = &self.edges[e];
                let u = if edge.a == v { edge.b } else { edge.a };
                let tu = self.nodes[u].q.t;
                let along = match direction {
                    TimeDirection::Forward => tu <= tv,
                    TimeDirection::Backward => tu >= tv,
                };
                if along && !seen[u] {
                    seen[u] = true;
                    stack.push(u);
                }
            }
        }
        seen
    }

    /// Distance of goal space `to` from the nearest member of `from`.
    pub(super) fn space_distance(
        &self,
        from: usize,
        to: usize,
        space: &StateSpace,
    ) -> Option<(f64, usize)> {
        let goal = &self.spaces[to].goal;
        self.spaces[from]
            .members
            .iter()
            .map(|&m| (goal.distance(space, &self.nodes[m].q), m))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
    }

    /// Dijkstra from the start along time-monotone edges to any goal member;
    /// the node sequence with the edge used to enter each node.
    pub(super) fn solution(&self) -> Option<Vec<(usize, usize)>> {
        #[derive(PartialEq)]
        struct Item(f64, usize);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.nodes.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut via: Vec<Option<usize>> = vec![None; n];
        let start = self.spaces[START].members[0];
        dist[start] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push(Item(0.0, start));
        while let Some(Item(d, u)) = heap.pop() {
            if d > dist[u] {
                continue;
            }
            if self.nodes[u].space == GOAL {
                let mut seq = vec![];
                let mut x = u;
                while let Some(e) = via[x] {
                    seq.push((x, e));
                    let edge = &self.edges[e];
                    x = if edge.a == x { edge.b } else { edge.a };
                }
                seq.reverse();
                return Some(seq);
            }
            for &e in &self.adj[u] {
                let edge = &self.edges[e];
                let v = if edge.a == u { edge.b } else { edge.a };
                if self.nodes[v].q.t < self.nodes[u].q.t {
                    continue;
                }
                let nd = d + edge.length;
                if nd < dist[v] {
                    dist[v] = nd;
                    via[v] = Some(e);
                    heap.push(Item(nd, v));
                }
            }
        }
        None
    }

    /// Smallest goal distance among configurations reached from the start by
    /// time-monotone paths (nodes and the ends of runs from them).
    pub(super) fn best_distance(&self, problem: &Problem) -> f64 {
        let start = self.spaces[START].members[0];
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![start];
        seen[start] = true;
        let mut best = f64::INFINITY;
        while let Some(u) = stack.pop() {
            let d = problem.goal.distance(&problem.space, &self.nodes[u].q);
            best = best.min(d).min(self.run_best[u]);
            for &e in &self.adj[u] {
                let edge = &self.edges[e];
                let v = if edge.a == u { edge.b } else { edge.a };
                if !seen[v] && self.nodes[v].q.t >= self.nodes[u].q.t {
                    seen[v] = true;
                    stack.push(v);
                }
            }
        }
        best
    }

    /// The configurations of the node sequence `seq` (from the start), and
    /// the intermediate goal spaces it passes through with the index of the
    /// configuration where it arrives in each (a connection between two
    /// members of one goal space stays in it).
    pub(super) fn path_from(
        &self,
        seq: &[(usize, usize)],
    ) -> (Vec<Config>, Vec<(GoalSpace, usize)>) {
        let mut out = vec![self.nodes[self.spaces[START].members[0]].q];
        let mut passed = Vec::new();
        let mut last_space = START;
        for &(to, e) in seq {
            let edge = &self.edges[e];
            let forward = edge.b == to;
            let mut cs: Vec<Config> = edge.configs.clone();
            if !forward {
                cs.reverse();
            }
            out.extend(cs.into_iter().skip(1));
            let id = self.nodes[to].space;
            let space = &self.spaces[id];
            if space.kind == Kind::Intermediate && id != last_space {
                passed.push((space.goal, out.len() - 1));
            }
            last_space = id;
        }
        (out, passed)
    }
}
