# Checks a run's corresponded/ against the shapes package's generalized Procrustes analysis
# (Dryden, procGPA): the partial Procrustes coordinates (aligned.csv) and the PCA shares
# (pca.csv) computed independently from corresponded.csv.
#
#   Rscript docs/scripts/check_gpa.R RESULTS   # RESULTS: the --out folder of a run
#
# procGPA(scale = TRUE) fits full Procrustes (each shape scaled by cos rho); contourmaps, like
# geomorph's gpagen, keeps every shape at unit centroid size (partial Procrustes). So procGPA's
# rotated shapes are brought to unit size and turned, all by one rotation, onto our frame
# before they are compared.
suppressMessages(library(shapes))
out <- commandArgs(TRUE)[1]
read_shapes <- function(file) {
  d <- read.csv(file.path(out, "corresponded", file))
  names <- sort(unique(d$shape))
  lapply(names, function(s) {
    r <- d[d$shape == s, ]
    r <- r[order(r$point), ]
    cbind(r$x, r$y)
  })
}
given <- read_shapes("corresponded.csv")
ours <- read_shapes("aligned.csv")
x <- array(unlist(lapply(given, as.vector)), c(nrow(given[[1]]), 2, length(given)))
g <- procGPA(x, scale = TRUE, reflect = FALSE)
unit <- function(m) {
  m <- sweep(m, 2, colMeans(m))
  m / sqrt(sum(m^2))
}
theirs <- lapply(seq_along(given), function(s) unit(g$rotated[, , s]))
mean_of <- function(l) Reduce(`+`, l) / length(l)
sv <- svd(t(mean_of(theirs)) %*% mean_of(ours))
R <- sv$u %*% t(sv$v)
stopifnot(det(R) > 0)
theirs <- lapply(theirs, function(m) m %*% R)
rms <- sapply(seq_along(ours), function(s) sqrt(mean((theirs[[s]] - ours[[s]])^2)))
cat(sprintf("%d shapes of %d points\n", length(ours), nrow(ours[[1]])))
cat(sprintf("largest RMS difference of a shape's aligned coordinates: %.1e (RMS coordinate %.3f)\n",
            max(rms), sqrt(mean(ours[[1]]^2))))
v <- prcomp(t(sapply(theirs, function(m) as.vector(t(m)))))$sdev^2
pca <- read.csv(file.path(out, "corresponded/pca.csv"))
share <- as.numeric(pca[pca$kind == "share", grep("^PC", names(pca))])
cat(sprintf("PC1-PC3 share, procGPA + prcomp: %.2f%% %.2f%% %.2f%%\n", 100 * v[1] / sum(v),
            100 * v[2] / sum(v), 100 * v[3] / sum(v)))
cat(sprintf("PC1-PC3 share, pca.csv:          %.2f%% %.2f%% %.2f%%\n", 100 * share[1],
            100 * share[2], 100 * share[3]))
