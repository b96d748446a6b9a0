<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="feedthrough" instantiationToken="{9bf62c69995569fb-mimic}" description="y = gain * u + offset (direct feedthrough; arrays with `size`)" generationTool="mimic 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="feedthrough" canHandleVariableCommunicationStepSize="true" canReturnEarlyAfterIntermediateUpdate="false" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"/>
  <ModelVariables>
    <Float64 name="time" valueReference="5" causality="independent" variability="continuous" description="simulation time"/>
    <Int64 name="size" valueReference="0" causality="structuralParameter" variability="fixed" initial="exact" start="3"/>
    <Float64 name="gain" valueReference="1" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="offset" valueReference="2" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="u" valueReference="3" causality="input" variability="continuous" start="0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
