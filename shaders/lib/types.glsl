// Constants and structures shared by the shaders and the C++ core (DESIGN.md section 5).
// Kept apart from the functions: in C++ the types are public, the functions TU-local.

const int LINEA_CHEB_MAX_DEGREE = 16;
const int LINEA_CHEB_MAX_COEFFS = LINEA_CHEB_MAX_DEGREE + 2;

struct ChebFit {
  float shininess;  // n
  float thetaC;     // cut-off angle, in (0, pi/2]
  int count;        // number of antiderivative coefficients used (degree + 2)
  float c[LINEA_CHEB_MAX_COEFFS];
};

