<?xml version="1.0" encoding="UTF-8"?>
<!-- A minimal FMI 2.0 co-simulation FMU written in C, independent of corrugation-fmu: a
     first-order lag dx/dt = (u - x)/T. Used by fmu/tests/host.rs to test our FMI host. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FirstOrderLag"
  guid="{6c1f1f52-3a8e-4e0b-9d57-first-order-lag}"
  description="First-order lag dx/dt = (u - x)/T, explicit Euler or exact exponential update per step"
  generationTool="hand-written (corrugation host tests)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="FirstOrderLag"
    canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Time"><Real quantity="Time" unit="s"/></SimpleType>
    <SimpleType name="Integrator">
      <Enumeration>
        <Item name="euler" value="1" description="explicit Euler: x += h (u - x) / T"/>
        <Item name="exact" value="2" description="exact for constant u: x = u + (x - u) exp(-h / T)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="T" valueReference="0" causality="parameter" variability="fixed" description="time constant">
      <Real declaredType="Time" start="0.5"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="x0" valueReference="1" causality="parameter" variability="fixed" description="initial state">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="u" valueReference="2" causality="input" variability="continuous" description="input">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="x" valueReference="3" causality="output" variability="continuous" initial="calculated" description="state">
      <Real/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="steps" valueReference="4" causality="output" variability="discrete" initial="calculated" description="completed steps">
      <Integer/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="clampNegative" valueReference="5" causality="parameter" variability="fixed" description="clamp x at 0 from below">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="label" valueReference="6" causality="parameter" variability="fixed" description="free text">
      <String start="lag"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="method" valueReference="7" causality="parameter" variability="fixed" description="integrator">
      <Enumeration declaredType="Integrator" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4"/>
      <Unknown index="5"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
