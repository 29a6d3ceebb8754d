//! The four cat-soleus benchmarks of Millard, Stutzig, Fehr & Siebert (2024).

pub mod analysis;
